#include "posesynth/forest/forest_evaluation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <tuple>
#include <utility>

#include "posesynth/core/error.h"
#include "posesynth/core/progress_bar.h"
#include "posesynth/forest/forest_training_data.h"
#include "posesynth/io/image_io.h"
#include "posesynth/render/renderer.h"

namespace posesynth {
namespace {

// A pair of neighbours jumps when their coordinates differ by more than
// this: at 1 m a Kinect pixel (f = 572 px) covers 1.75 mm of a surface that
// faces the camera, 3.5 mm of one seen at 60 degrees.
constexpr float kJumpMm = 10.0f;

struct Tally {
  int num_images = 0;
  int64_t intersection = 0, united = 0, truth = 0, with_depth = 0;
  std::vector<float> errors_mm;
  std::vector<float> centre_errors_mm;
  std::vector<float> segmented_errors_mm;
  NeighbourJumps jumps, truth_jumps;
};

void Add(const NeighbourJumps& more, NeighbourJumps* sum) {
  sum->pairs += more.pairs;
  sum->jumps += more.jumps;
}

// The median of values (reordered) and the share of them <= 20 mm.
std::pair<double, double> MedianAndWithin20mm(std::vector<float>* values) {
  if (values->empty()) return {0.0, 0.0};
  std::vector<float>& v = *values;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  const double median = v[v.size() / 2];
  const double within =
      static_cast<double>(std::count_if(v.begin(), v.end(),
                                        [](float e) { return e <= 20.0f; })) /
      v.size();
  return {median, within};
}

}  // namespace

std::vector<ObjectForestAccuracy> EvaluateForest(
    const Forest& forest, const BopDataset& dataset, const std::string& split,
    int max_images, int max_render_triangles, int num_threads,
    bool show_progress) {
  const std::vector<std::pair<int, int>> frames =
      SplitImages(dataset, split, max_images);
  if (frames.empty()) throw Error(dataset.root() + "/" + split + ": no images");
  std::map<int, int> index;
  for (size_t k = 0; k < forest.objects().size(); ++k) {
    index[forest.objects()[k].obj_id] = static_cast<int>(k);
  }
  std::vector<Tally> tallies(forest.objects().size());
  std::unique_ptr<Renderer> renderer;
  std::map<int, int> mesh_ids;
  std::unique_ptr<ProgressBar> progress;
  if (show_progress) {
    progress =
        std::make_unique<ProgressBar>(static_cast<int64_t>(frames.size()),
                                      "evaluating forest on " + split, "img");
  }
  for (const auto& [scene_id, im_id] : frames) {
    const Frame frame = dataset.LoadFrame(split, scene_id, im_id);
    if (frame.rgb.empty() || frame.depth_mm.empty()) {
      throw Error(dataset.ScenePath(split, scene_id) + ": image " +
                  std::to_string(im_id) + " lacks rgb or depth");
    }
    const int width = frame.rgb.cols, height = frame.rgb.rows;
    const RenderOutput render = RenderGroundTruth(
        dataset, frame, max_render_triangles, &renderer, &mesh_ids);
    const ForestPrediction prediction =
        forest.Predict(frame.rgb, frame.depth_mm, num_threads);
    const FeatureImage image(frame.rgb, frame.depth_mm);

    for (size_t k = 0; k < forest.objects().size(); ++k) {
      const int obj_id = forest.objects()[k].obj_id;
      cv::Mat truth = cv::Mat::zeros(height, width, CV_8UC1);
      cv::Mat visible_instance = cv::Mat::zeros(height, width, CV_16UC1);
      bool present = false;
      for (size_t i = 0; i < frame.gt.size(); ++i) {
        if (frame.gt[i].obj_id != obj_id) continue;
        present = true;
        const cv::Mat mask = dataset.LoadMaskVisib(
            split, scene_id, im_id, static_cast<int>(i), frame.rgb.size());
        truth |= mask;
        visible_instance.setTo(static_cast<uint16_t>(i + 1), mask);
      }
      Tally& tally = tallies[k];
      tally.num_images += present;
      const ObjectPrediction& object = prediction.ForObject(obj_id);
      // Read at visible pixels only, which exist only where it is present.
      const cv::Mat combined =
          present ? object.CombinedCoordinatesMm() : cv::Mat();
      // Visible pixels with depth, labelled by instance, for the speckle.
      cv::Mat visible = cv::Mat::zeros(height, width, CV_16UC1);
      for (int y = 0; y < height; ++y) {
        for (int x = 0; x < width; ++x) {
          if (!image.HasDepth(x, y)) continue;
          const bool is_object = truth.at<uint8_t>(y, x) != 0;
          const bool predicted = object.probability.at<float>(y, x) > 0.5f;
          ++tally.with_depth;
          tally.truth += is_object;
          tally.intersection += is_object && predicted;
          tally.united += is_object || predicted;
          const uint16_t instance = visible_instance.at<uint16_t>(y, x);
          if (!is_object || render.label.at<uint16_t>(y, x) != instance) {
            continue;
          }
          visible.at<uint16_t>(y, x) = instance;
          const cv::Vec3f c = combined.at<cv::Vec3f>(y, x);
          const cv::Vec3f g = render.object_coordinates_mm.at<cv::Vec3f>(y, x);
          const ForestObject& box = forest.objects()[k];
          const Eigen::Vector3f centre =
              box.box_min_mm + 0.5f * box.box_size_mm;
          tally.centre_errors_mm.push_back(static_cast<float>(
              cv::norm(g - cv::Vec3f(centre.x(), centre.y(), centre.z()))));
          const float error = std::isnan(c[0])
                                  ? std::numeric_limits<float>::infinity()
                                  : static_cast<float>(cv::norm(c - g));
          tally.errors_mm.push_back(error);
          if (predicted) tally.segmented_errors_mm.push_back(error);
        }
      }
      if (present) {
        Add(CountNeighbourJumps(combined, visible, kJumpMm), &tally.jumps);
        Add(CountNeighbourJumps(render.object_coordinates_mm, visible, kJumpMm),
            &tally.truth_jumps);
      }
    }
    if (progress) progress->Advance();
  }

  std::vector<ObjectForestAccuracy> accuracies;
  for (size_t k = 0; k < forest.objects().size(); ++k) {
    Tally& tally = tallies[k];
    ObjectForestAccuracy accuracy;
    accuracy.obj_id = forest.objects()[k].obj_id;
    accuracy.num_images = tally.num_images;
    accuracy.visible_pixels = static_cast<int64_t>(tally.errors_mm.size());
    accuracy.iou = tally.united > 0
                       ? static_cast<double>(tally.intersection) / tally.united
                       : 0.0;
    accuracy.trivial_iou =
        tally.with_depth > 0
            ? static_cast<double>(tally.truth) / tally.with_depth
            : 0.0;
    std::tie(accuracy.median_error_mm, accuracy.within_20mm) =
        MedianAndWithin20mm(&tally.errors_mm);
    std::tie(accuracy.trivial_median_error_mm, accuracy.trivial_within_20mm) =
        MedianAndWithin20mm(&tally.centre_errors_mm);
    accuracy.segmented_pixels =
        static_cast<int64_t>(tally.segmented_errors_mm.size());
    std::tie(accuracy.segmented_median_error_mm,
             accuracy.segmented_within_20mm) =
        MedianAndWithin20mm(&tally.segmented_errors_mm);
    accuracy.neighbour_pairs = tally.jumps.pairs;
    accuracy.jump_share = tally.jumps.Share();
    accuracy.truth_jump_share = tally.truth_jumps.Share();
    accuracies.push_back(accuracy);
  }
  return accuracies;
}

NeighbourJumps CountNeighbourJumps(const cv::Mat& coordinates_mm,
                                   const cv::Mat& region, float jump_mm) {
  if (coordinates_mm.type() != CV_32FC3 || region.type() != CV_16UC1 ||
      coordinates_mm.size() != region.size()) {
    throw Error(
        "neighbour jumps: coordinates must be CV_32FC3 and the region "
        "CV_16UC1, of the same size");
  }
  NeighbourJumps count;
  const float jump_squared_mm2 = jump_mm * jump_mm;
  auto count_pair = [&](int x, int y, int qx, int qy) {
    const uint16_t label = region.at<uint16_t>(y, x);
    if (label == 0 || region.at<uint16_t>(qy, qx) != label) return;
    ++count.pairs;
    const cv::Vec3f d = coordinates_mm.at<cv::Vec3f>(y, x) -
                        coordinates_mm.at<cv::Vec3f>(qy, qx);
    // A NaN makes the comparison false: counted as a jump.
    count.jumps += !(d.dot(d) <= jump_squared_mm2);
  };
  for (int y = 0; y < region.rows; ++y) {
    for (int x = 0; x < region.cols; ++x) {
      if (x + 1 < region.cols) count_pair(x, y, x + 1, y);
      if (y + 1 < region.rows) count_pair(x, y, x, y + 1);
    }
  }
  return count;
}

RenderOutput RenderGroundTruth(const BopDataset& dataset, const Frame& frame,
                               int max_render_triangles,
                               std::unique_ptr<Renderer>* renderer,
                               std::map<int, int>* mesh_ids) {
  if (!*renderer) {
    *renderer = std::make_unique<Renderer>(frame.rgb.cols, frame.rgb.rows);
  }
  std::vector<RenderObject> objects;
  for (size_t i = 0; i < frame.gt.size(); ++i) {
    const int obj_id = frame.gt[i].obj_id;
    if (!mesh_ids->count(obj_id)) {
      const Mesh mesh = dataset.LoadModel(obj_id).mesh;
      (*mesh_ids)[obj_id] = (*renderer)->AddMesh(
          max_render_triangles > 0 ? Decimate(mesh, max_render_triangles)
                                   : mesh);
    }
    RenderObject object;
    object.mesh_id = (*mesh_ids)[obj_id];
    object.pose = frame.gt[i].pose;
    object.label = static_cast<uint16_t>(i + 1);
    objects.push_back(object);
  }
  return (*renderer)->Render(frame.camera, objects);
}

cv::Mat ProbabilityImage(const cv::Mat& probability) {
  cv::Mat grey;
  probability.convertTo(grey, CV_8UC1, 255.0);
  return grey;
}

cv::Mat CoordinateImage(const cv::Mat& coordinates_mm,
                        const ForestObject& object) {
  cv::Mat bgr = cv::Mat::zeros(coordinates_mm.size(), CV_8UC3);
  for (int y = 0; y < coordinates_mm.rows; ++y) {
    for (int x = 0; x < coordinates_mm.cols; ++x) {
      const cv::Vec3f c = coordinates_mm.at<cv::Vec3f>(y, x);
      if (std::isnan(c[0])) continue;
      cv::Vec3b& out = bgr.at<cv::Vec3b>(y, x);
      for (int a = 0; a < 3; ++a) {
        const float relative =
            (c[a] - object.box_min_mm[a]) / object.box_size_mm[a];
        // Axis a goes to R, G, B: BGR index 2 - a.
        out[2 - a] = static_cast<uint8_t>(
            std::clamp(relative * 255.0f + 0.5f, 0.0f, 255.0f));
      }
    }
  }
  return bgr;
}

}  // namespace posesynth
