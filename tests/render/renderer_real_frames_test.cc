// Against reality: LM-O objects rendered at their ground-truth poses on the
// bundled real frames must cover the boxes that BOP's annotation computed
// from its own renders, and an overlay PNG shows the silhouettes on the RGB.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <map>
#include <memory>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "posesynth/io/bop_dataset.h"
#include "posesynth/io/image_io.h"
#include "posesynth/render/renderer.h"

namespace posesynth {
namespace {

constexpr int kSceneId = 2;

class RealFramesTest : public ::testing::TestWithParam<int> {
 protected:
  static void SetUpTestSuite() {
    dataset_ = new BopDataset(POSESYNTH_SOURCE_DIR "/data/lmo");
    // Room for the image and half of it on every side: BOP's bbox_obj
    // covers the whole silhouette, also where it leaves the image.
    renderer_ = new Renderer(2 * 640, 2 * 480);
  }
  static void TearDownTestSuite() {
    delete renderer_;
    delete dataset_;
    renderer_ = nullptr;
    dataset_ = nullptr;
    mesh_ids_.clear();
  }

  static int MeshId(int obj_id) {
    auto it = mesh_ids_.find(obj_id);
    if (it == mesh_ids_.end()) {
      it = mesh_ids_
               .emplace(obj_id,
                        renderer_->AddMesh(dataset_->LoadModel(obj_id).mesh))
               .first;
    }
    return it->second;
  }

  static BopDataset* dataset_;
  static Renderer* renderer_;
  static std::map<int, int> mesh_ids_;
};

BopDataset* RealFramesTest::dataset_ = nullptr;
Renderer* RealFramesTest::renderer_ = nullptr;
std::map<int, int> RealFramesTest::mesh_ids_;

// One colour (BGR) per LM-O object.
cv::Scalar ObjectColor(int obj_id) {
  static const std::map<int, cv::Scalar> colors = {
      {1, {0, 0, 255}},    {5, {0, 255, 0}},     {6, {255, 0, 0}},
      {8, {0, 255, 255}},  {9, {255, 0, 255}},   {10, {255, 255, 0}},
      {11, {0, 128, 255}}, {12, {255, 255, 255}}};
  const auto it = colors.find(obj_id);
  return it == colors.end() ? cv::Scalar(128, 128, 128) : it->second;
}

TEST_P(RealFramesTest, GroundTruthSilhouettesMatchBopBoxes) {
  const int im_id = GetParam();
  const Frame frame = dataset_->LoadFrame("test", kSceneId, im_id);
  ASSERT_FALSE(frame.rgb.empty());
  ASSERT_EQ(frame.gt.size(), frame.gt_info.size());
  ASSERT_EQ(frame.gt.size(), 8u);
  const Camera& camera = frame.camera;
  const int width = camera.width(), height = camera.height();
  // Output pixel (col, row) samples image point (col - width / 2,
  // row - height / 2).
  RenderWindow canvas;
  canvas.x0 = -width / 2;
  canvas.y0 = -height / 2;
  canvas.width = 2 * width;
  canvas.height = 2 * height;
  canvas.output_width = 2 * width;
  canvas.output_height = 2 * height;
  const cv::Rect image_in_canvas(width / 2, height / 2, width, height);

  cv::Mat overlay = frame.rgb.clone();
  int max_corner_error_px = 0;
  for (size_t i = 0; i < frame.gt.size(); ++i) {
    const GroundTruthInstance& gt = frame.gt[i];
    const InstanceInfo& info = frame.gt_info[i];
    const RenderOutput out = renderer_->RenderCrop(
        camera, {{MeshId(gt.obj_id), gt.pose, 1}}, canvas);
    const cv::Mat mask = out.label != 0;
    const cv::Rect box = cv::boundingRect(mask);
    ASSERT_GT(box.area(), 0) << "obj " << gt.obj_id;
    // BOP: [x_min, y_min, x_max - x_min, y_max - y_min] of the mask.
    const std::array<int, 4> rendered = {box.x - width / 2, box.y - height / 2,
                                         box.x - width / 2 + box.width - 1,
                                         box.y - height / 2 + box.height - 1};
    const std::array<int, 4> annotated = {info.bbox_obj[0], info.bbox_obj[1],
                                          info.bbox_obj[0] + info.bbox_obj[2],
                                          info.bbox_obj[1] + info.bbox_obj[3]};
    for (int k = 0; k < 4; ++k) {
      EXPECT_NEAR(rendered[k], annotated[k], 3)
          << "image " << im_id << " obj " << gt.obj_id << " box corner " << k;
      max_corner_error_px =
          std::max(max_corner_error_px, std::abs(rendered[k] - annotated[k]));
    }
    // The silhouette's area inside the image is BOP's px_count_all.
    const cv::Mat mask_in_image = mask(image_in_canvas);
    EXPECT_NEAR(cv::countNonZero(mask_in_image), info.px_count_all,
                0.05 * info.px_count_all)
        << "image " << im_id << " obj " << gt.obj_id;

    std::vector<std::vector<cv::Point>> contours;
    cv::findContours(mask_in_image.clone(), contours, cv::RETR_EXTERNAL,
                     cv::CHAIN_APPROX_NONE);
    cv::drawContours(overlay, contours, -1, ObjectColor(gt.obj_id), 1,
                     cv::LINE_8);
    cv::putText(overlay, std::to_string(gt.obj_id),
                cv::Point(annotated[0], std::max(annotated[1] - 3, 10)),
                cv::FONT_HERSHEY_SIMPLEX, 0.4, ObjectColor(gt.obj_id), 1);
  }
  RecordProperty("max_box_corner_error_px", max_corner_error_px);
  WriteColorImage(std::string(POSESYNTH_BINARY_DIR) +
                      "/test_outputs/render_overlay_" + std::to_string(im_id) +
                      ".png",
                  overlay);
}

INSTANTIATE_TEST_SUITE_P(LmoScene2, RealFramesTest,
                         ::testing::Values(8, 499, 1071));

}  // namespace
}  // namespace posesynth
