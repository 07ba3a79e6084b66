// posesynth_color_stats: colour statistics of the pixels of each object
// inside its visible ground-truth masks (the models rendered at their
// ground-truth poses; an instance's visible mask is where it is the
// front-most model), per object over a split: mean and standard deviation
// of R, G and B, HSV saturation and value, and the mean colour difference
// of pixels 4 px apart (the texture the forest's colour features see); row
// 0 is the background (no model in front). Run on a camera's frames and on
// generated ones of the same objects, the two tables say how far the
// generator's colours are from the camera's. Writes the table as CSV to
// --output.
#include <gflags/gflags.h>
#include <glog/logging.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "app_flags.h"
#include "posesynth/core/atomic_file.h"
#include "posesynth/core/error.h"
#include "posesynth/core/progress_bar.h"
#include "posesynth/eval/color_statistics.h"
#include "posesynth/io/bop_dataset.h"
#include "posesynth/io/mesh.h"
#include "posesynth/render/render_allocator.h"
#include "posesynth/render/renderer.h"

DEFINE_string(dataset, "", "Root of a dataset in the BOP layout.");
DEFINE_string(split, "test", "Split whose frames are measured.");
DEFINE_string(models, "",
              "Root of the BOP dataset holding the models (models/); empty: "
              "--dataset.");
DEFINE_string(objects, "", "Comma-separated obj_ids; empty: all annotated.");
DEFINE_int32(max_images, 0, "Frames measured at most (0: all).");
DEFINE_int32(min_visible_pixels, 100,
             "Instances with fewer visible pixels are left out.");
DEFINE_string(output, "", "CSV of the table (empty: none).");

namespace posesynth {
namespace {

constexpr int kRenderTriangles = 20000;

int Run() {
  if (FLAGS_dataset.empty()) throw Error("--dataset is required");
  const BopDataset dataset(FLAGS_dataset);
  const BopDataset models(FLAGS_models.empty() ? FLAGS_dataset : FLAGS_models);
  const std::vector<int> wanted = ParseIdList("objects", FLAGS_objects);

  struct FrameRef {
    int scene_id, im_id;
  };
  std::vector<FrameRef> frames;
  for (int scene_id : dataset.SceneIds(FLAGS_split)) {
    for (int im_id : dataset.ImageIds(FLAGS_split, scene_id)) {
      frames.push_back({scene_id, im_id});
    }
  }
  if (FLAGS_max_images > 0 &&
      static_cast<int>(frames.size()) > FLAGS_max_images) {
    frames.resize(FLAGS_max_images);
  }
  if (frames.empty()) {
    throw Error(FLAGS_dataset + ": split '" + FLAGS_split + "' has no frames");
  }

  std::unique_ptr<Renderer> renderer;
  std::map<int, int> mesh_ids;  // obj_id -> renderer mesh
  std::map<int, ColorStatistics> statistics;
  ProgressBar progress(static_cast<int64_t>(frames.size()), "measuring", "img");
  for (const FrameRef& ref : frames) {
    const Frame frame = dataset.LoadFrame(FLAGS_split, ref.scene_id, ref.im_id);
    if (frame.rgb.empty()) {
      throw Error(dataset.ScenePath(FLAGS_split, ref.scene_id) + " image " +
                  std::to_string(ref.im_id) + ": no colour image");
    }
    if (!renderer) {
      renderer = std::make_unique<Renderer>(frame.camera.width(),
                                            frame.camera.height());
    }
    std::vector<RenderObject> objects;
    for (size_t k = 0; k < frame.gt.size(); ++k) {
      const int obj_id = frame.gt[k].obj_id;
      if (!mesh_ids.count(obj_id)) {
        mesh_ids[obj_id] = renderer->AddMesh(
            Decimate(models.LoadModel(obj_id).mesh, kRenderTriangles));
      }
      objects.push_back(
          {mesh_ids[obj_id], frame.gt[k].pose, static_cast<uint16_t>(k + 1)});
    }
    const RenderOutput render = renderer->Render(frame.camera, objects);
    statistics[0].Add(frame.rgb, render.label == 0);
    for (size_t k = 0; k < frame.gt.size(); ++k) {
      const int obj_id = frame.gt[k].obj_id;
      if (!wanted.empty() &&
          std::find(wanted.begin(), wanted.end(), obj_id) == wanted.end()) {
        continue;
      }
      const cv::Mat visible = render.label == static_cast<int>(k + 1);
      if (cv::countNonZero(visible) < FLAGS_min_visible_pixels) continue;
      statistics[obj_id].Add(frame.rgb, visible);
    }
    progress.Advance();
  }

  std::printf("\n%6s %9s %6s %6s %6s %6s %6s %6s %6s %6s %6s\n", "obj",
              "pixels", "R", "G", "B", "std R", "std G", "std B", "sat",
              "value", "pair d");
  std::ostringstream csv;
  if (!FLAGS_output.empty()) {
    csv << "obj_id,pixels,mean_r,mean_g,mean_b,std_r,std_g,std_b,saturation,"
           "value,pair_difference\n";
  }
  for (const auto& [obj_id, s] : statistics) {
    const Eigen::Vector3d mean = s.MeanRgb(), spread = s.StdRgb();
    std::printf(
        "%6d %9lld %6.1f %6.1f %6.1f %6.1f %6.1f %6.1f %6.3f %6.3f %6.1f\n",
        obj_id, static_cast<long long>(s.pixels()), mean[0], mean[1], mean[2],
        spread[0], spread[1], spread[2], s.MeanSaturation(), s.MeanValue(),
        s.MeanPairDifference());
    if (!FLAGS_output.empty()) {
      csv << obj_id << ',' << s.pixels() << ',' << mean[0] << ',' << mean[1]
          << ',' << mean[2] << ',' << spread[0] << ',' << spread[1] << ','
          << spread[2] << ',' << s.MeanSaturation() << ',' << s.MeanValue()
          << ',' << s.MeanPairDifference() << '\n';
    }
  }
  if (!FLAGS_output.empty()) WriteFileAtomically(FLAGS_output, csv.str());
  return 0;
}

}  // namespace
}  // namespace posesynth

int main(int argc, char** argv) {
  return posesynth::RunApp(
      "posesynth_color_stats",
      "posesynth_color_stats --dataset=DIR [--split=test] [--models=DIR] "
      "[--output=FILE.csv]\n"
      "Colour statistics of each object's pixels inside its visible "
      "ground-truth masks.",
      argc, argv, [] {
        LOG(INFO) << "posesynth_color_stats: deterministic, no seed\n"
                  << gflags::CommandlineFlagsIntoString();
        // Renders each instance's silhouette.
        posesynth::ConfigureAllocatorForRendering();
        return posesynth::Run();
      });
}
