// posesynth_tune_energy: chooses the weights and thresholds of
// BrachmannEnergy by cross-validation on a validation split, as Brachmann
// et al. 2014 choose theirs (and Krull et al. 2015, Sec. 2.1, describe:
// "a few parameters which can be trained via discriminative
// cross-validation"). For every annotated instance of the validation split,
// the RANSAC hypotheses are drawn once and each is rendered once; the raw
// comparisons (BrachmannResiduals) are then re-weighed for every point of a
// grid over (lambda_coord, lambda_obj, tau_depth, tau_coord, min_probability)
// with lambda_depth = 1 (E is invariant to a common scale). The criterion is
// the percentage of instances whose lowest-energy hypothesis is correct
// (ADD/ADD-S < 10% of the diameter), the refinement-free part of the
// pipeline that the energy decides. Prints the best settings as flag lines.
//
//   posesynth_tune_energy --flagfile=configs/paper.flags --dataset=/tmp/val
//       --split=test --forest=/tmp/forest.bin

#include <gflags/gflags.h>
#include <glog/logging.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "app_flags.h"
#include "estimate_flags.h"
#include "forest_flags.h"
#include "posesynth/core/error.h"
#include "posesynth/core/progress_bar.h"
#include "posesynth/eval/pose_errors.h"
#include "posesynth/forest/forest.h"
#include "posesynth/io/bop_dataset.h"
#include "posesynth/render/rasterizer_threads.h"
#include "posesynth/render/render_allocator.h"

DEFINE_string(dataset, "", "BOP dataset root of the validation split");
DEFINE_string(split, "test", "validation split");
DEFINE_string(objects, "", "comma-separated object ids; empty: the forest's");
DEFINE_string(forest, "", "forest file (required)");
DEFINE_uint64(seed, 1, "random seed; frame k uses Rng(seed).Fork(k)");
DEFINE_int32(max_frames, 0, "use only the first N frames (0: all)");

namespace posesynth {
namespace {

const std::vector<double> kWeights = {0.0, 0.25, 0.5, 1.0, 2.0, 4.0};
const std::vector<double> kDepthThresholdsMm = {10, 20, 50, 100};
const std::vector<double> kCoordinateThresholdsMm = {10, 20, 50, 100};
const std::vector<double> kMinProbabilities = {0.001, 0.01, 0.1};

// The three terms of one hypothesis at every threshold of the grid.
struct HypothesisTerms {
  std::vector<double> depth, coordinate, probability;
  double flags_energy = 0.0;  // E under the flags' own settings
  bool correct = false;
};

int Run() {
  if (FLAGS_dataset.empty() || FLAGS_forest.empty()) {
    throw Error("--dataset and --forest are required");
  }
  const std::vector<int> ids = ParseIdList("objects", FLAGS_objects);
  RasterizeOnTheDrawingThread();
  const BopDataset dataset(FLAGS_dataset);
  const Forest forest = LoadForestWithFlags(FLAGS_forest);
  std::set<int> wanted(ids.begin(), ids.end());
  if (wanted.empty()) {
    for (const ForestObject& object : forest.objects()) {
      wanted.insert(object.obj_id);
    }
  }
  std::map<int, ObjectModel> models;
  std::map<int, PoseErrors> errors;
  for (int obj_id : wanted) {
    models.emplace(obj_id, dataset.LoadModel(obj_id));
    errors.emplace(obj_id, PoseErrors(dataset.LoadEvalModel(obj_id)));
  }
  const PoseEstimatorConfig config = EstimatorConfigFromFlags();
  BrachmannEnergyConfig energy_config = EnergyConfigFromFlags().brachmann;
  BrachmannEnergy energy(energy_config);
  LOG(INFO) << "posesynth_tune_energy: seed " << FLAGS_seed
            << "\nconfiguration:\n"
            << gflags::CommandlineFlagsIntoString();

  std::vector<std::pair<int, int>> frames;
  for (int scene_id : dataset.SceneIds(FLAGS_split)) {
    for (int im_id : dataset.ImageIds(FLAGS_split, scene_id)) {
      frames.push_back({scene_id, im_id});
    }
  }
  if (FLAGS_max_frames > 0 &&
      static_cast<int>(frames.size()) > FLAGS_max_frames) {
    frames.resize(FLAGS_max_frames);
  }
  std::vector<std::vector<HypothesisTerms>> instances;
  {
    ProgressBar progress(static_cast<int64_t>(frames.size()),
                         "rendering hypotheses", "img");
    for (size_t k = 0; k < frames.size(); ++k) {
      const Frame frame =
          dataset.LoadFrame(FLAGS_split, frames[k].first, frames[k].second);
      const ForestPrediction prediction =
          forest.Predict(frame.rgb, frame.depth_mm, 0);
      Rng rng = Rng(FLAGS_seed).Fork(k);
      for (const GroundTruthInstance& instance : frame.gt) {
        if (!wanted.count(instance.obj_id)) continue;
        Observation observation;
        observation.camera = &frame.camera;
        observation.depth_mm = &frame.depth_mm;
        observation.prediction = &prediction.ForObject(instance.obj_id);
        observation.model = &models.at(instance.obj_id);
        const Hypotheses hypotheses =
            GenerateHypotheses(observation, config.hypotheses, rng);
        std::vector<HypothesisTerms> terms;
        for (const Pose& pose : hypotheses.poses) {
          const BrachmannResiduals residuals =
              energy.ComputeResiduals(observation, pose);
          HypothesisTerms t;
          t.correct = errors.at(instance.obj_id).IsCorrect(pose, instance.pose);
          t.flags_energy = BrachmannEnergy::Combine(residuals, energy_config);
          BrachmannEnergyConfig c = energy_config;
          double depth, coordinate, probability;
          for (size_t i = 0; i < kDepthThresholdsMm.size(); ++i) {
            c.depth_threshold_mm = kDepthThresholdsMm[i];
            c.coordinate_threshold_mm = kCoordinateThresholdsMm[i];
            BrachmannEnergy::Terms(residuals, c, &depth, &coordinate,
                                   &probability);
            t.depth.push_back(depth);
            t.coordinate.push_back(coordinate);
          }
          for (double p : kMinProbabilities) {
            c.min_probability = p;
            BrachmannEnergy::Terms(residuals, c, &depth, &coordinate,
                                   &probability);
            t.probability.push_back(probability);
          }
          terms.push_back(t);
        }
        instances.push_back(terms);  // empty: counts as wrong
      }
      progress.Advance();
    }
  }
  if (instances.empty()) throw Error("no validation instance of the objects");

  struct Result {
    double percent = 0.0;
    double coordinate_weight, probability_weight, depth_mm, coordinate_mm,
        min_probability;
  };
  std::vector<Result> results;
  for (double wc : kWeights) {
    for (double wo : kWeights) {
      for (size_t d = 0; d < kDepthThresholdsMm.size(); ++d) {
        for (size_t y = 0; y < kCoordinateThresholdsMm.size(); ++y) {
          for (size_t p = 0; p < kMinProbabilities.size(); ++p) {
            int correct = 0;
            for (const std::vector<HypothesisTerms>& terms : instances) {
              double best = 1e300;
              bool best_correct = false;
              for (const HypothesisTerms& t : terms) {
                const double e =
                    t.depth[d] + wc * t.coordinate[y] + wo * t.probability[p];
                if (e < best) {
                  best = e;
                  best_correct = t.correct;
                }
              }
              correct += best_correct;
            }
            results.push_back({100.0 * correct / instances.size(), wc, wo,
                               kDepthThresholdsMm[d],
                               kCoordinateThresholdsMm[y],
                               kMinProbabilities[p]});
          }
        }
      }
    }
  }
  CHECK(!results.empty()) << "the grid of settings is empty";
  int flags_correct = 0;
  for (const std::vector<HypothesisTerms>& terms : instances) {
    double best = 1e300;
    bool best_correct = false;
    for (const HypothesisTerms& t : terms) {
      if (t.flags_energy < best) {
        best = t.flags_energy;
        best_correct = t.correct;
      }
    }
    flags_correct += best_correct;
  }
  std::stable_sort(
      results.begin(), results.end(),
      [](const Result& a, const Result& b) { return a.percent > b.percent; });
  std::printf("\n%zu validation instances, %zu settings\n", instances.size(),
              results.size());
  std::printf("%9s %8s %8s %8s %8s %8s\n", "correct%", "l_coord", "l_obj",
              "tau_d", "tau_y", "p_min");
  for (size_t i = 0; i < std::min<size_t>(10, results.size()); ++i) {
    const Result& r = results[i];
    std::printf("%9.1f %8.2f %8.2f %8.0f %8.0f %8.3f\n", r.percent,
                r.coordinate_weight, r.probability_weight, r.depth_mm,
                r.coordinate_mm, r.min_probability);
  }
  std::printf(
      "the flags' own settings (lambda %g / %g / %g, tau %g / %g mm, p_min "
      "%g): %.1f%%\n",
      energy_config.depth_weight, energy_config.coordinate_weight,
      energy_config.probability_weight, energy_config.depth_threshold_mm,
      energy_config.coordinate_threshold_mm, energy_config.min_probability,
      100.0 * flags_correct / instances.size());
  const Result& best = results.front();
  std::printf(
      "\nbest (for configs/paper.flags):\n--brachmann_depth_weight=1\n"
      "--brachmann_coordinate_weight=%g\n--brachmann_probability_weight=%g\n"
      "--brachmann_depth_threshold_mm=%g\n"
      "--brachmann_coordinate_threshold_mm=%g\n"
      "--brachmann_min_probability=%g\n",
      best.coordinate_weight, best.probability_weight, best.depth_mm,
      best.coordinate_mm, best.min_probability);
  return 0;
}

}  // namespace
}  // namespace posesynth

int main(int argc, char** argv) {
  return posesynth::RunApp(
      "posesynth_tune_energy",
      "posesynth_tune_energy --dataset=ROOT --forest=FILE [--split=test]", argc,
      argv, [] {
        // The energies render every pose they score.
        posesynth::ConfigureAllocatorForRendering();
        return posesynth::Run();
      });
}
