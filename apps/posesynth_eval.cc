// posesynth_eval: evaluates a BOP results CSV against a dataset in the BOP
// layout with the paper's criterion (Krull et al. 2015, Sec. 4.1: ADD, or
// ADD-S for symmetric objects, below 10% of the diameter; missing estimates
// are wrong) and the BOP errors (ADD, ADD-S, MSSD, MSPD, rotation and
// translation error). Prints percent correct per object, on average and by
// occlusion (the paper's Fig. 5), and writes
//   <out>/errors.csv                  one row per ground-truth instance
//   <out>/summary.json                the table's numbers
//   <out>/accuracy_vs_occlusion.png   the occlusion plot
#include <gflags/gflags.h>
#include <glog/logging.h>

#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "app_flags.h"
#include "posesynth/core/error.h"
#include "posesynth/eval/accuracy_plot.h"
#include "posesynth/eval/evaluation.h"
#include "posesynth/eval/evaluation_summary.h"
#include "posesynth/io/bop_dataset.h"
#include "posesynth/io/bop_results.h"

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

namespace {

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
  posesynth::WriteInstanceEvaluationsCsv(errors_path, evaluation.instances);
  posesynth::WriteSummaryJson(summary_path, summary);
  posesynth::WriteAccuracyVersusOcclusionPlot(plot_path, summary);

  std::cout << "\n" << posesynth::FormatSummaryTable(summary) << "\n";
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
        // Deterministic: no random numbers, so no seed.
        LOG(INFO) << "posesynth_eval --dataset=" << FLAGS_dataset
                  << " --split=" << FLAGS_split
                  << " --results=" << FLAGS_results << " --out=" << FLAGS_out
                  << " --objects=" << FLAGS_objects
                  << " --scene_ids=" << FLAGS_scene_ids
                  << " --correct_fraction_of_diameter="
                  << FLAGS_correct_fraction_of_diameter;
        return Run();
      });
}
