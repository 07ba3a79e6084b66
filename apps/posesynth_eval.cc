// posesynth_eval: evaluates a BOP results CSV against a dataset in the BOP
// layout with the paper's criterion (Krull et al. 2015, Sec. 4.1: ADD, or
// ADD-S for symmetric objects, below 10% of the diameter; missing estimates
// are wrong) and the BOP errors (ADD, ADD-S, MSSD, MSPD, rotation and
// translation error). Prints percent correct per object, on average and by
// occlusion (the paper's Fig. 5), and writes
//   <out>/errors.csv                  one row per ground-truth instance
//   <out>/summary.json                the table's numbers
//   <out>/accuracy_vs_occlusion.png   the occlusion plot
// With --targets=test_targets_bop19.json, also the BOP Challenge 2019 score
// (EvaluateBop19: VSD, MSSD, MSPD, their recall curves and AR) on those
// targets:
//   <out>/bop19_errors.csv            one row per estimate and instance
//   <out>/summary.json                under "bop19"
//   <out>/recall_vs_threshold.png     the recall curves
#include <gflags/gflags.h>
#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "app_flags.h"
#include "posesynth/core/error.h"
#include "posesynth/eval/accuracy_plot.h"
#include "posesynth/eval/bop19_evaluation.h"
#include "posesynth/eval/evaluation.h"
#include "posesynth/eval/evaluation_summary.h"
#include "posesynth/eval/recall_plot.h"
#include "posesynth/io/bop_dataset.h"
#include "posesynth/io/bop_results.h"
#include "posesynth/io/bop_targets.h"
#include "posesynth/render/rasterizer_threads.h"
#include "posesynth/render/render_allocator.h"
#include "posesynth/render/renderer.h"

DEFINE_string(dataset, "", "Root of a dataset in the BOP layout.");
DEFINE_string(split, "test", "Split of the dataset to evaluate on.");
DEFINE_string(results, "",
              "BOP results CSV (scene_id,im_id,obj_id,score,R,t,time).");
DEFINE_string(out, "", "Output directory (created if missing).");
DEFINE_string(objects, "",
              "Comma-separated obj_ids to evaluate; empty: every object of "
              "the ground truth.");
DEFINE_string(scene_ids, "",
              "Comma-separated scene ids to evaluate; empty: every scene of "
              "the split.");
DEFINE_double(correct_fraction_of_diameter, 0.1,
              "A pose is correct when ADD (ADD-S for symmetric objects) is "
              "below this fraction of the object diameter (Krull et al. 2015, "
              "Sec. 4.1: 0.1).");

DEFINE_string(targets, "",
              "BOP test_targets_bop19.json: also the BOP 2019 score (VSD, "
              "MSSD, MSPD, recall curves, AR) on its targets");
DEFINE_int32(threads, 2,
             "--targets: images whose BOP 2019 errors are computed in "
             "parallel (one renderer each); the results do not depend on it");
DEFINE_double(vsd_delta_mm, 15.0,
              "VSD's misalignment tolerance delta (BOP 2019: 15 mm for LM-O "
              "and most datasets, 5 for ITODD)");

namespace {

// The BOP 2019 score of the estimates on the targets of --targets, with
// depth renders of the models_eval/ meshes on this thread. Each render
// covers only the pixels its model can reach (the projection of its
// bounding box's corners, which holds the projection of the model when all
// lie in front of the camera) and is 0 elsewhere, as a whole render is.
posesynth::Bop19Evaluation EvaluateTargets(
    const posesynth::BopDataset& dataset,
    const std::vector<posesynth::PoseEstimate>& estimates) {
  posesynth::RasterizeOnTheDrawingThread();
  const auto make_renderer = [&dataset]() -> posesynth::DepthRenderFunction {
    // Each thread's renderer and meshes, alive as long as its function.
    auto renderer = std::make_shared<std::unique_ptr<posesynth::Renderer>>();
    auto meshes = std::make_shared<std::map<int, int>>();
    return [&dataset, renderer, meshes](int obj_id, const posesynth::Pose& pose,
                                        const posesynth::Camera& camera) {
      if (!*renderer) {
        *renderer = std::make_unique<posesynth::Renderer>(camera.width(),
                                                          camera.height());
      }
      if (!meshes->count(obj_id)) {
        (*meshes)[obj_id] =
            (*renderer)->AddMesh(dataset.LoadEvalModel(obj_id).mesh);
      }
      const std::vector<posesynth::RenderObject> object = {
          {meshes->at(obj_id), pose, 1}};
      const posesynth::ModelInfo& info = dataset.models_info().at(obj_id);
      double u0 = camera.width(), v0 = camera.height(), u1 = -1, v1 = -1;
      bool in_front = true;
      for (int corner = 0; corner < 8; ++corner) {
        Eigen::Vector3d point = info.min_mm;
        for (int axis = 0; axis < 3; ++axis) {
          if (corner & (1 << axis)) point[axis] += info.size_mm[axis];
        }
        const Eigen::Vector3d camera_point = pose * point;
        in_front = in_front && camera_point.z() > 10.0;  // the near plane
        const Eigen::Vector2d pixel = camera.Project(camera_point);
        u0 = std::min(u0, pixel.x());
        v0 = std::min(v0, pixel.y());
        u1 = std::max(u1, pixel.x());
        v1 = std::max(v1, pixel.y());
      }
      if (!in_front) return (*renderer)->Render(camera, object).depth_mm;
      cv::Mat depth(camera.height(), camera.width(), CV_32FC1, cv::Scalar(0));
      const cv::Rect window =
          cv::Rect(cv::Point(static_cast<int>(std::floor(u0)) - 1,
                             static_cast<int>(std::floor(v0)) - 1),
                   cv::Point(static_cast<int>(std::ceil(u1)) + 2,
                             static_cast<int>(std::ceil(v1)) + 2)) &
          cv::Rect(0, 0, camera.width(), camera.height());
      if (window.area() == 0) return depth;
      posesynth::RenderWindow crop;
      crop.x0 = window.x;
      crop.y0 = window.y;
      crop.width = crop.output_width = window.width;
      crop.height = crop.output_height = window.height;
      (*renderer)
          ->RenderCrop(camera, object, crop)
          .depth_mm.copyTo(depth(window));
      return depth;
    };
  };
  posesynth::Bop19Options options;
  options.split = FLAGS_split;
  options.thresholds.vsd_delta_mm = FLAGS_vsd_delta_mm;
  options.show_progress = true;
  options.num_threads = FLAGS_threads;
  return posesynth::EvaluateBop19(dataset, estimates, FLAGS_results,
                                  posesynth::ReadBopTargets(FLAGS_targets),
                                  FLAGS_targets, options, make_renderer);
}

int Run() {
  if (FLAGS_dataset.empty() || FLAGS_results.empty() || FLAGS_out.empty()) {
    throw posesynth::Error("--dataset, --results and --out are required");
  }
  if (!(FLAGS_correct_fraction_of_diameter > 0.0)) {
    throw posesynth::Error("--correct_fraction_of_diameter must be positive");
  }
  posesynth::EvaluationOptions options;
  options.split = FLAGS_split;
  options.obj_ids = posesynth::ParseIdList("objects", FLAGS_objects);
  options.scene_ids = posesynth::ParseIdList("scene_ids", FLAGS_scene_ids);
  options.correct_fraction_of_diameter = FLAGS_correct_fraction_of_diameter;
  options.show_progress = true;

  const posesynth::BopDataset dataset(FLAGS_dataset);
  const std::vector<posesynth::PoseEstimate> estimates =
      posesynth::ReadBopResults(FLAGS_results);
  LOG(INFO) << "read " << estimates.size() << " estimates from "
            << FLAGS_results;

  const posesynth::Evaluation evaluation =
      posesynth::EvaluatePoseEstimates(dataset, estimates, options);
  const posesynth::EvaluationSummary summary = posesynth::Summarize(evaluation);

  const std::string errors_path = FLAGS_out + "/errors.csv";
  const std::string summary_path = FLAGS_out + "/summary.json";
  const std::string plot_path = FLAGS_out + "/accuracy_vs_occlusion.png";
  if (!(FLAGS_vsd_delta_mm > 0.0)) {
    throw posesynth::Error("--vsd_delta_mm must be positive");
  }
  std::unique_ptr<posesynth::Bop19Evaluation> bop19;
  if (!FLAGS_targets.empty()) {
    bop19 = std::make_unique<posesynth::Bop19Evaluation>(
        EvaluateTargets(dataset, estimates));
  }
  posesynth::WriteInstanceEvaluationsCsv(errors_path, evaluation.instances);
  posesynth::WriteSummaryJson(summary_path, summary,
                              bop19 ? &bop19->score : nullptr);
  posesynth::WriteAccuracyVersusOcclusionPlot(plot_path, summary);

  std::cout << "\n" << posesynth::FormatSummaryTable(summary) << "\n";
  if (bop19) {
    posesynth::WriteBop19ErrorsCsv(FLAGS_out + "/bop19_errors.csv", *bop19);
    posesynth::WriteRecallPlot(FLAGS_out + "/recall_vs_threshold.png",
                               bop19->score);
    std::cout << posesynth::FormatBop19Table(bop19->score) << "\n"
              << bop19->num_estimates_used << " of " << bop19->num_estimates
              << " estimates scored; beyond a target's inst_count: "
              << bop19->num_estimates_beyond_count
              << "; of an image that is no target of their object: "
              << bop19->num_estimates_of_no_target << "\n";
  }
  LOG(INFO) << "wrote " << errors_path << ", " << summary_path << ", "
            << plot_path;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return posesynth::RunApp(
      "posesynth_eval",
      "posesynth_eval --dataset=DIR --split=test --results=FILE.csv "
      "--out=DIR [--objects=1,5] [--scene_ids=2]\n"
      "Percent of correct poses (ADD / ADD-S < 10% of the diameter) per "
      "object and by occlusion, with the BOP errors per instance.",
      argc, argv, [] {
        // VSD renders the models.
        posesynth::ConfigureAllocatorForRendering();
        // Deterministic: no random numbers, so no seed.
        LOG(INFO) << "posesynth_eval --dataset=" << FLAGS_dataset
                  << " --split=" << FLAGS_split
                  << " --results=" << FLAGS_results << " --out=" << FLAGS_out
                  << " --objects=" << FLAGS_objects
                  << " --scene_ids=" << FLAGS_scene_ids
                  << " --correct_fraction_of_diameter="
                  << FLAGS_correct_fraction_of_diameter
                  << " --targets=" << FLAGS_targets
                  << " --vsd_delta_mm=" << FLAGS_vsd_delta_mm;
        return Run();
      });
}
