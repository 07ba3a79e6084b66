#include "posesynth/forest/forest_visualization.h"

#include <cstdio>
#include <map>
#include <memory>
#include <opencv2/core.hpp>

#include "posesynth/forest/forest_evaluation.h"
#include "posesynth/forest/forest_training_data.h"
#include "posesynth/io/image_io.h"
#include "posesynth/render/renderer.h"

namespace posesynth {

std::vector<std::string> WriteForestVisualization(
    const Forest& forest, const BopDataset& dataset,
    const ForestVisualizationOptions& options) {
  const std::vector<std::pair<int, int>> frames =
      SplitImages(dataset, options.split, options.max_images);
  std::unique_ptr<Renderer> renderer;
  std::map<int, int> mesh_ids;
  std::vector<std::string> stems;
  for (const auto& [scene_id, im_id] : frames) {
    const Frame frame = dataset.LoadFrame(options.split, scene_id, im_id);
    const ForestPrediction prediction =
        forest.Predict(frame.rgb, frame.depth_mm, options.num_threads);
    const RenderOutput truth = RenderGroundTruth(
        dataset, frame, options.max_render_triangles, &renderer, &mesh_ids);
    char stem[64];
    std::snprintf(stem, sizeof(stem), "/%06d_%06d", scene_id, im_id);
    const std::string base = options.output_dir + stem;
    WriteColorImage(base + "_rgb.png", frame.rgb);
    for (size_t k = 0; k < forest.objects().size(); ++k) {
      const ObjectPrediction& object = prediction.objects[k];
      const std::string prefix = base + "_obj" + std::to_string(object.obj_id);
      WriteMaskImage(prefix + "_probability.png",
                     ProbabilityImage(object.probability));
      cv::Mat visible = cv::Mat::zeros(truth.label.size(), CV_8UC1);
      for (size_t i = 0; i < frame.gt.size(); ++i) {
        if (frame.gt[i].obj_id == object.obj_id) {
          visible |=
              (truth.label == static_cast<uint16_t>(i + 1)) &
              dataset.LoadMaskVisib(options.split, scene_id, im_id,
                                    static_cast<int>(i), truth.label.size());
        }
      }
      cv::Mat true_coordinates =
          CoordinateImage(truth.object_coordinates_mm, forest.objects()[k]);
      true_coordinates.setTo(cv::Scalar(0, 0, 0), visible == 0);
      WriteColorImage(prefix + "_truth_coordinates.png", true_coordinates);
      const auto write_coordinates = [&](const std::string& path,
                                         const cv::Mat& coordinates_mm) {
        cv::Mat coordinates =
            CoordinateImage(coordinates_mm, forest.objects()[k]);
        coordinates.setTo(cv::Scalar(0, 0, 0), object.probability <= 0.5f);
        WriteColorImage(path, coordinates);
      };
      for (int t = 0; t < object.num_trees(); ++t) {
        write_coordinates(
            prefix + "_tree" + std::to_string(t) + "_coordinates.png",
            object.tree_coordinates_mm[t]);
      }
      write_coordinates(prefix + "_combined_coordinates.png",
                        object.CombinedCoordinatesMm());
    }
    stems.push_back(base);
  }
  return stems;
}

}  // namespace posesynth
