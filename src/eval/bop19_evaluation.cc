#include "posesynth/eval/bop19_evaluation.h"

#include <algorithm>
#include <cstdio>
#include <map>
#include <memory>
#include <numeric>
#include <set>
#include <sstream>
#include <tuple>

#include "posesynth/core/atomic_file.h"
#include "posesynth/core/error.h"
#include "posesynth/core/parallel_for.h"
#include "posesynth/core/progress_bar.h"
#include "posesynth/eval/pose_errors.h"
#include "posesynth/eval/vsd.h"

namespace posesynth {
namespace {

using Key = std::tuple<int, int, int>;  // scene_id, im_id, obj_id

}  // namespace

Bop19Evaluation EvaluateBop19(const BopDataset& dataset,
                              const std::vector<PoseEstimate>& estimates,
                              const std::string& results_path,
                              const std::vector<BopTarget>& targets,
                              const std::string& targets_path,
                              const Bop19Options& options,
                              const DepthRendererFactory& make_renderer) {
  Bop19Evaluation evaluation;
  evaluation.thresholds = options.thresholds;
  evaluation.num_estimates = static_cast<int>(estimates.size());
  std::set<int> target_objects;
  std::set<Key> target_keys;
  for (const BopTarget& target : targets) {
    target_objects.insert(target.obj_id);
    target_keys.insert({target.scene_id, target.im_id, target.obj_id});
  }
  // Every target's frame must exist before anything is rendered.
  std::map<int, std::set<int>> images;
  for (const BopTarget& target : targets) {
    if (!images.count(target.scene_id)) {
      std::vector<int> scene_ids = dataset.SceneIds(options.split);
      if (!std::count(scene_ids.begin(), scene_ids.end(), target.scene_id)) {
        throw Error(targets_path + ": scene " +
                    std::to_string(target.scene_id) + " is not in " +
                    dataset.root() + "/" + options.split);
      }
      const std::vector<int> ids =
          dataset.ImageIds(options.split, target.scene_id);
      images[target.scene_id] = std::set<int>(ids.begin(), ids.end());
    }
    if (!images[target.scene_id].count(target.im_id)) {
      throw Error(targets_path + ": image " + std::to_string(target.im_id) +
                  " of scene " + std::to_string(target.scene_id) +
                  " is not in " +
                  dataset.ScenePath(options.split, target.scene_id));
    }
  }

  // The estimates of each target, in the results' order.
  std::map<Key, std::vector<const PoseEstimate*>> by_target;
  for (const PoseEstimate& estimate : estimates) {
    if (!target_objects.count(estimate.obj_id)) {
      throw Error(results_path + ": an estimate of object " +
                  std::to_string(estimate.obj_id) + " (scene " +
                  std::to_string(estimate.scene_id) + ", image " +
                  std::to_string(estimate.im_id) + "), which no target of " +
                  targets_path + " asks for");
    }
    const Key key{estimate.scene_id, estimate.im_id, estimate.obj_id};
    if (!target_keys.count(key)) {
      ++evaluation.num_estimates_of_no_target;
      continue;
    }
    by_target[key].push_back(&estimate);
  }
  // The errors' models, loaded once and then only read by every thread.
  std::map<int, std::unique_ptr<PoseErrors>> errors_of;
  for (int obj_id : target_objects) {
    errors_of[obj_id] =
        std::make_unique<PoseErrors>(dataset.LoadEvalModel(obj_id));
  }
  // The targets by image, in the file's order of first appearance.
  std::vector<std::vector<size_t>> by_image;
  std::map<std::pair<int, int>, size_t> image_of;
  for (size_t t = 0; t < targets.size(); ++t) {
    const auto key = std::make_pair(targets[t].scene_id, targets[t].im_id);
    const auto found = image_of.emplace(key, by_image.size());
    if (found.second) by_image.emplace_back();
    by_image[found.first->second].push_back(t);
  }
  std::unique_ptr<ProgressBar> progress;
  if (options.show_progress) {
    progress = std::make_unique<ProgressBar>(
        static_cast<int64_t>(targets.size()), "BOP 2019 errors", "targets");
  }
  evaluation.targets.resize(targets.size());
  std::vector<int> used(targets.size(), 0), beyond(targets.size(), 0);
  ParallelFor(
      static_cast<int64_t>(by_image.size()), options.num_threads, [&]() {
        auto render_depth =
            std::make_shared<DepthRenderFunction>(make_renderer());
        return [&, render_depth](int64_t image) {
          const BopTarget& first = targets[by_image[image].front()];
          const Frame frame =
              dataset.LoadFrame(options.split, first.scene_id, first.im_id);
          const std::string where =
              dataset.ScenePath(options.split, first.scene_id) + ", image " +
              std::to_string(first.im_id);
          if (frame.depth_mm.empty()) {
            throw Error(where + ": no depth image, which VSD needs");
          }
          if (frame.gt_info.size() != frame.gt.size()) {
            throw Error(where +
                        ": no scene_gt_info.json, whose visib_fract "
                        "decides which instances count");
          }
          for (size_t t : by_image[image]) {
            const BopTarget& target = targets[t];
            TargetErrors& result = evaluation.targets[t];
            result.scene_id = target.scene_id;
            result.im_id = target.im_id;
            result.obj_id = target.obj_id;
            result.image_width = frame.camera.width();
            const PoseErrors& errors = *errors_of.at(target.obj_id);
            result.diameter_mm = errors.diameter_mm();
            std::vector<cv::Mat> gt_depths;
            for (size_t g = 0; g < frame.gt.size(); ++g) {
              if (frame.gt[g].obj_id != target.obj_id) continue;
              result.gt_index.push_back(static_cast<int>(g));
              result.gt_valid.push_back(frame.gt_info[g].visib_fract >=
                                        options.thresholds.min_visib_fract);
              gt_depths.push_back((*render_depth)(
                  target.obj_id, frame.gt[g].pose, frame.camera));
            }
            // The inst_count estimates of highest score; ties keep the
            // results' order (Python's stable sort).
            std::vector<const PoseEstimate*> ranked;
            const auto found =
                by_target.find({target.scene_id, target.im_id, target.obj_id});
            if (found != by_target.end()) ranked = found->second;
            std::stable_sort(ranked.begin(), ranked.end(),
                             [](const PoseEstimate* a, const PoseEstimate* b) {
                               return a->score > b->score;
                             });
            if (static_cast<int>(ranked.size()) > target.inst_count) {
              beyond[t] = static_cast<int>(ranked.size()) - target.inst_count;
              ranked.resize(target.inst_count);
            }
            used[t] = static_cast<int>(ranked.size());
            for (const PoseEstimate* estimate : ranked) {
              result.scores.push_back(estimate->score);
              const cv::Mat depth_est =
                  (*render_depth)(target.obj_id, estimate->pose, frame.camera);
              std::vector<PairErrors> row;
              for (size_t g = 0; g < result.gt_index.size(); ++g) {
                const Pose& truth = frame.gt[result.gt_index[g]].pose;
                PairErrors pair;
                pair.vsd = VsdErrors(depth_est, gt_depths[g], frame.depth_mm,
                                     frame.camera, result.diameter_mm,
                                     options.thresholds.vsd_delta_mm,
                                     options.thresholds.vsd_taus);
                pair.mssd_mm = errors.MssdMm(estimate->pose, truth);
                pair.mspd_px =
                    errors.MspdPx(estimate->pose, truth, frame.camera);
                row.push_back(pair);
              }
              result.errors.push_back(row);
            }
            if (progress) progress->Advance();
          }
        };
      });
  evaluation.num_estimates_used = std::accumulate(used.begin(), used.end(), 0);
  evaluation.num_estimates_beyond_count =
      std::accumulate(beyond.begin(), beyond.end(), 0);
  evaluation.score = ScoreBop19(evaluation.targets, options.thresholds);
  return evaluation;
}

void WriteBop19ErrorsCsv(const std::string& path,
                         const Bop19Evaluation& evaluation) {
  const Bop19Thresholds& thresholds = evaluation.thresholds;
  std::ostringstream out;
  out.precision(10);
  out << "scene_id,im_id,obj_id,est_rank,score,gt_index,gt_valid";
  for (double tau : thresholds.vsd_taus) out << ",vsd_" << tau;
  out << ",mssd_mm,mspd_px\n";
  for (const TargetErrors& target : evaluation.targets) {
    for (size_t e = 0; e < target.errors.size(); ++e) {
      for (size_t g = 0; g < target.gt_index.size(); ++g) {
        const PairErrors& pair = target.errors[e][g];
        out << target.scene_id << ',' << target.im_id << ',' << target.obj_id
            << ',' << e << ',' << target.scores[e] << ',' << target.gt_index[g]
            << ',' << (target.gt_valid[g] ? 1 : 0);
        for (double vsd : pair.vsd) out << ',' << vsd;
        out << ',' << pair.mssd_mm << ',' << pair.mspd_px << '\n';
      }
    }
  }
  WriteFileAtomically(path, out.str());
}

std::string FormatBop19Table(const Bop19Score& score) {
  std::ostringstream out;
  char line[160];
  std::snprintf(line, sizeof(line), "%-22s %7s %7s %7s %7s %7s\n",
                "BOP 2019 (recall)", "targets", "AR_VSD", "AR_MSSD", "AR_MSPD",
                "AR");
  out << line;
  const auto row = [&](const std::string& name, const Bop19Recalls& r) {
    std::snprintf(line, sizeof(line), "%-22s %7d %7.3f %7.3f %7.3f %7.3f\n",
                  name.c_str(), r.num_targets, r.vsd.average_recall,
                  r.mssd.average_recall, r.mspd.average_recall, r.ar);
    out << line;
  };
  for (const auto& [obj_id, recalls] : score.objects) {
    row("object " + std::to_string(obj_id), recalls);
  }
  row("all targets", score.all);
  return out.str();
}

}  // namespace posesynth
