#include "posesynth/synth/dataset_generator.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <set>
#include <sstream>

#include "posesynth/core/error.h"
#include "posesynth/io/bop_dataset.h"
#include "posesynth/io/bop_scene.h"
#include "posesynth/io/image_io.h"

namespace posesynth {
namespace {

namespace fs = std::filesystem;

std::string OutputDir(const std::string& name) {
  const std::string dir =
      std::string(POSESYNTH_BINARY_DIR) + "/synth_test/" + name;
  fs::remove_all(dir);
  return dir;
}

GeneratorConfig TinyConfig() {
  GeneratorConfig config;
  config.models_root = POSESYNTH_SOURCE_DIR "/data/lmo";
  config.obj_ids = {1, 5, 6, 8};
  config.distractor_roots = {POSESYNTH_SOURCE_DIR "/data/lm_extra"};
  config.num_primitives = 4;
  config.num_background_textures = 2;
  config.max_render_triangles = 3000;
  config.camera = KinectCamera(160, 120);
  config.num_scenes = 2;
  config.images_per_scene = 3;
  config.num_threads = 2;
  return config;
}

std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Relative path -> contents of every file under root.
std::map<std::string, std::string> Files(const std::string& root) {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(root)) {
    if (entry.is_regular_file()) {
      files[fs::relative(entry.path(), root).string()] =
          ReadBytes(entry.path().string());
    }
  }
  return files;
}

TEST(KinectCamera, ScalesLmoIntrinsicsAboutPixelCentres) {
  const Camera full = KinectCamera(640, 480);
  EXPECT_DOUBLE_EQ(full.fx(), 572.4114);
  EXPECT_DOUBLE_EQ(full.cy(), 242.04899);
  const Camera quarter = KinectCamera(160, 120);
  EXPECT_DOUBLE_EQ(quarter.fx(), 572.4114 / 4);
  // The principal point's footprint [cx - 0.5, cx + 0.5] scales by 1/4.
  EXPECT_DOUBLE_EQ(quarter.cx() + 0.5, (325.2611 + 0.5) / 4);
}

TEST(DatasetGenerator, IsDeterministicForASeedWhateverTheThreads) {
  GeneratorConfig config = TinyConfig();
  config.num_scenes = 1;
  config.images_per_scene = 2;
  const std::string a = OutputDir("det_a"), b = OutputDir("det_b"),
                    c = OutputDir("det_c");
  GenerateTestSplit(config, a, Rng(42));
  GenerateTrainSplit(config, a, Rng(42));
  config.num_threads = 1;
  GenerateTestSplit(config, b, Rng(42));
  GenerateTrainSplit(config, b, Rng(42));
  GenerateTestSplit(config, c, Rng(43));
  const auto files_a = Files(a), files_b = Files(b);
  ASSERT_GT(files_a.size(), 20u);
  EXPECT_EQ(files_a.size(), files_b.size());
  for (const auto& [path, bytes] : files_a) {
    ASSERT_TRUE(files_b.count(path)) << path;
    EXPECT_TRUE(files_b.at(path) == bytes) << path << " differs";
  }
  // Another seed gives other images.
  EXPECT_NE(ReadBytes(a + "/test/000000/depth/000000.png"),
            ReadBytes(c + "/test/000000/depth/000000.png"));
}

// Reads the written split back through the io module and recounts every
// scene_gt_info.json entry from the written masks and depth.
void CheckSplit(const std::string& root, const std::string& split,
                const GeneratorConfig& config, int expected_instances) {
  const BopDataset dataset(root);
  EXPECT_EQ(dataset.models_info().size(), config.obj_ids.size());
  for (int obj_id : config.obj_ids) {
    EXPECT_TRUE(fs::exists(dataset.ModelPath(obj_id))) << obj_id;
  }
  int frames = 0;
  for (int scene_id : dataset.SceneIds(split)) {
    for (int im_id : dataset.ImageIds(split, scene_id)) {
      const Frame frame = dataset.LoadFrame(split, scene_id, im_id);
      ++frames;
      EXPECT_EQ(frame.rgb.cols, 160);
      EXPECT_EQ(frame.depth_mm.rows, 120);
      EXPECT_DOUBLE_EQ(frame.camera.fx(), config.camera.fx());
      EXPECT_DOUBLE_EQ(frame.depth_scale, config.depth_scale);
      ASSERT_EQ(static_cast<int>(frame.gt.size()), expected_instances);
      ASSERT_EQ(frame.gt_info.size(), frame.gt.size());
      EXPECT_GT(cv::countNonZero(frame.depth_mm > 0), 0);
      const std::string dir = dataset.ScenePath(split, scene_id);
      for (size_t i = 0; i < frame.gt.size(); ++i) {
        char name[64];
        std::snprintf(name, sizeof(name), "/%06d_%06zu.png", im_id, i);
        const cv::Mat mask = ReadMaskImage(dir + "/mask" + name);
        const cv::Mat visib = ReadMaskImage(dir + "/mask_visib" + name);
        const InstanceInfo& info = frame.gt_info[i];
        const int all = cv::countNonZero(mask);
        const int visible = cv::countNonZero(visib);
        EXPECT_EQ(info.px_count_all, all);
        EXPECT_EQ(info.px_count_visib, visible);
        EXPECT_EQ(info.px_count_valid,
                  cv::countNonZero(cv::Mat(mask & (frame.depth_mm > 0))));
        // The visible part is part of the whole silhouette.
        EXPECT_EQ(cv::countNonZero(cv::Mat(visib & ~mask)), 0);
        if (all > 0) {
          EXPECT_NEAR(info.visib_fract, double(visible) / all, 1e-6);
        }
        EXPECT_TRUE(std::count(config.obj_ids.begin(), config.obj_ids.end(),
                               frame.gt[i].obj_id) == 1);
        if (visible > 0) {
          const cv::Rect box = cv::boundingRect(visib);
          EXPECT_EQ(info.bbox_visib[0], box.x);
          EXPECT_EQ(info.bbox_visib[3], box.height);
          // bbox_obj holds the whole visible silhouette (to a pixel).
          EXPECT_LE(info.bbox_obj[0], box.x + 1);
          EXPECT_GE(info.bbox_obj[0] + info.bbox_obj[2], box.x + box.width - 1);
        }
      }
    }
  }
  EXPECT_GT(frames, 0);
}

TEST(DatasetGenerator, TestSplitReadsBackAndItsInfoMatchesTheMasks) {
  const GeneratorConfig config = TinyConfig();
  const std::string root = OutputDir("test_split");
  const GenerationSummary summary = GenerateTestSplit(config, root, Rng(1));
  EXPECT_EQ(summary.num_scenes, 2);
  EXPECT_EQ(summary.num_images, 6);
  ASSERT_EQ(summary.visib_fract.size(), 6u * 4u);
  CheckSplit(root, "test", config, 4);
  // Objects on a table seen from above hide one another in places.
  EXPECT_LT(
      *std::min_element(summary.visib_fract.begin(), summary.visib_fract.end()),
      0.95);
  const BopDataset dataset(root);
  const Frame frame = dataset.LoadFrame("test", 0, 0);
  std::set<int> ids;
  for (const GroundTruthInstance& gt : frame.gt) ids.insert(gt.obj_id);
  EXPECT_EQ(ids, std::set<int>(config.obj_ids.begin(), config.obj_ids.end()));
}

TEST(DatasetGenerator, TrainSplitShowsOneObjectOverAClutteredBackground) {
  GeneratorConfig config = TinyConfig();
  config.obj_ids = {1, 9};
  const std::string root = OutputDir("train_split");
  const GenerationSummary summary = GenerateTrainSplit(config, root, Rng(2));
  EXPECT_EQ(summary.num_scenes, 2);
  CheckSplit(root, "train", config, 1);
  const BopDataset dataset(root);
  EXPECT_EQ(dataset.SceneIds("train"), (std::vector<int>{1, 9}));
  for (int im_id = 0; im_id < config.images_per_scene; ++im_id) {
    const Frame frame = dataset.LoadFrame("train", 9, im_id);
    EXPECT_EQ(frame.gt[0].obj_id, 9);
    // Nothing stands in front of the object.
    EXPECT_GT(frame.gt_info[0].visib_fract, 0.99);
    const double z = frame.gt[0].pose.translation_mm().z();
    EXPECT_GE(z, config.train.min_distance_mm);
    EXPECT_LE(z, config.train.max_distance_mm);
    // The background is not one colour.
    char name[64];
    std::snprintf(name, sizeof(name), "/%06d_000000.png", im_id);
    const cv::Mat mask =
        ReadMaskImage(dataset.ScenePath("train", 9) + "/mask" + name);
    cv::Scalar mean, stddev;
    cv::meanStdDev(frame.rgb, mean, stddev, ~mask);
    EXPECT_GT(stddev[0] + stddev[1] + stddev[2], 15.0);
  }
}

TEST(DatasetGenerator, NoiseFreeDepthIsTheRenderedSurface) {
  GeneratorConfig config = TinyConfig();
  config.depth_noise = false;
  config.num_scenes = 1;
  config.images_per_scene = 1;
  config.depth_scale = 1.0;
  const std::string root = OutputDir("noise_free");
  GenerateTestSplit(config, root, Rng(3));
  const Frame frame = BopDataset(root).LoadFrame("test", 0, 0);
  // Without the sensor model no pixel inside a visible mask lacks depth.
  for (size_t i = 0; i < frame.gt_info.size(); ++i) {
    EXPECT_EQ(frame.gt_info[i].px_count_valid, frame.gt_info[i].px_count_all);
  }
  // With it, shadows, grazing angles and dropout remove some.
  config.depth_noise = true;
  const std::string noisy_root = OutputDir("noisy");
  GenerateTestSplit(config, noisy_root, Rng(3));
  const Frame noisy = BopDataset(noisy_root).LoadFrame("test", 0, 0);
  EXPECT_LT(cv::countNonZero(noisy.depth_mm > 0),
            cv::countNonZero(frame.depth_mm > 0));
}

// The angle between the camera's optical axis and the normal of the plane
// fitted (least squares) to the camera points of the pixels outside
// `objects` that have depth.
double TableTiltDeg(const Frame& frame, const cv::Mat& objects) {
  std::vector<Eigen::Vector3d> points;
  for (int y = 0; y < frame.depth_mm.rows; ++y) {
    for (int x = 0; x < frame.depth_mm.cols; ++x) {
      const float depth = frame.depth_mm.at<float>(y, x);
      if (objects.at<uint8_t>(y, x) || !(depth > 0)) continue;
      points.push_back(frame.camera.BackProject(Eigen::Vector2d(x, y), depth));
    }
  }
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3d& p : points) {
    scatter += (p - mean) * (p - mean).transpose();
  }
  const Eigen::Vector3d normal =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(scatter)
          .eigenvectors()
          .col(0);
  return std::acos(std::abs(normal.z())) * 180.0 / M_PI;
}

TEST(DatasetGenerator,
     PhotographsCoverTheTableAndTheCameraCanLookStraightDown) {
  // One pure green photograph: wherever the table, a wall or a photo box
  // shows, the rendered colour is a shade of green.
  const std::string photos = OutputDir("photos_source");
  fs::create_directories(photos);
  cv::imwrite(photos + "/green.png",
              cv::Mat(16, 16, CV_8UC3, cv::Scalar(0, 220, 0)));
  GeneratorConfig config = TinyConfig();
  config.num_scenes = 1;
  config.images_per_scene = 2;
  config.texture_paths = {photos};
  config.test.walls_per_scene = 2;
  config.test.photo_boxes_per_scene = 2;
  config.test.elevation_follows_occlusion = false;
  config.test.min_elevation_deg = 85.0;
  config.test.max_elevation_deg = 89.0;
  config.color_noise = false;
  config.depth_noise = false;
  const std::string root = OutputDir("photos");
  const GenerationSummary summary = GenerateTestSplit(config, root, Rng(4));
  EXPECT_EQ(summary.visib_fract.size(), 2u * 4u);
  CheckSplit(root, "test", config, 4);
  const BopDataset dataset(root);
  for (int im_id = 0; im_id < 2; ++im_id) {
    const Frame frame = dataset.LoadFrame("test", 0, im_id);
    // Outside every annotated object, most pixels are green (the table
    // fills the view from above; objects' shadows do not exist).
    cv::Mat objects = cv::Mat::zeros(frame.rgb.size(), CV_8UC1);
    for (size_t k = 0; k < frame.gt.size(); ++k) {
      objects |= ReadMaskImage(dataset.MaskVisibPath("test", 0, im_id, k));
    }
    int green = 0, background = 0;
    for (int y = 0; y < frame.rgb.rows; ++y) {
      for (int x = 0; x < frame.rgb.cols; ++x) {
        if (objects.at<uint8_t>(y, x)) continue;
        const cv::Vec3b c = frame.rgb.at<cv::Vec3b>(y, x);
        ++background;
        green += c[1] > 20 && c[0] == 0 && c[2] == 0;
      }
    }
    EXPECT_GT(green, 0.7 * background) << "image " << im_id;
    // Seen from 85-89 degrees above the table, the optical axis lies
    // within 10 degrees of the table's normal (the look-at point is
    // jittered): the normal of the plane fitted to the background's depth.
    EXPECT_LT(TableTiltDeg(frame, objects), 10.0) << "image " << im_id;
  }
  // Reproducible for a seed.
  const std::string again = OutputDir("photos_again");
  GenerateTestSplit(config, again, Rng(4));
  EXPECT_EQ(Files(root), Files(again));
}

TEST(DatasetGenerator, ObjectColourGainsTintEachObjectAndNothingElse) {
  GeneratorConfig config = TinyConfig();
  config.num_scenes = 1;
  config.images_per_scene = 1;
  config.color_noise = false;
  config.depth_noise = false;
  const std::string plain_root = OutputDir("untinted");
  GenerateTestSplit(config, plain_root, Rng(5));
  config.object_color_gain_sigma = 0.5;
  const std::string tinted_root = OutputDir("tinted");
  GenerateTestSplit(config, tinted_root, Rng(5));
  // The gains are drawn after everything else: depth, masks and ground
  // truth stay those of the untinted images.
  std::map<std::string, std::string> plain = Files(plain_root);
  std::map<std::string, std::string> tinted = Files(tinted_root);
  const std::string rgb_name = "test/000000/rgb/000000.png";
  EXPECT_NE(plain.at(rgb_name), tinted.at(rgb_name));
  plain.erase(rgb_name);
  tinted.erase(rgb_name);
  EXPECT_EQ(plain, tinted);

  const Frame before = BopDataset(plain_root).LoadFrame("test", 0, 0);
  const Frame after = BopDataset(tinted_root).LoadFrame("test", 0, 0);
  ASSERT_EQ(before.gt.size(), 4u);
  // Each object's pixels are its untinted pixels times one gain per
  // channel (up to rounding and clamping); the gains differ between
  // objects.
  std::vector<cv::Vec3d> gains;
  for (size_t k = 0; k < before.gt.size(); ++k) {
    const cv::Mat mask = BopDataset(plain_root)
                             .LoadMaskVisib("test", 0, 0, static_cast<int>(k),
                                            before.rgb.size());
    cv::Vec3d sum_before(0, 0, 0), sum_after(0, 0, 0);
    std::vector<std::pair<cv::Vec3b, cv::Vec3b>> pixels;
    for (int y = 0; y < mask.rows; ++y) {
      for (int x = 0; x < mask.cols; ++x) {
        if (!mask.at<uint8_t>(y, x)) continue;
        const cv::Vec3b b = before.rgb.at<cv::Vec3b>(y, x);
        const cv::Vec3b a = after.rgb.at<cv::Vec3b>(y, x);
        pixels.push_back({b, a});
        for (int c = 0; c < 3; ++c) {
          sum_before[c] += b[c];
          sum_after[c] += a[c];
        }
      }
    }
    ASSERT_GT(pixels.size(), 20u) << "object " << before.gt[k].obj_id;
    cv::Vec3d gain;
    for (int c = 0; c < 3; ++c) gain[c] = sum_after[c] / sum_before[c];
    int off = 0;
    for (const auto& [b, a] : pixels) {
      for (int c = 0; c < 3; ++c) {
        if (a[c] == 255) continue;  // clamped
        off += std::abs(a[c] - gain[c] * b[c]) > 1.0 + 0.05 * b[c];
      }
    }
    EXPECT_LT(off, 0.02 * 3 * pixels.size())
        << "object " << before.gt[k].obj_id << " gains " << gain;
    gains.push_back(gain);
  }
  double largest_difference = 0;
  for (size_t k = 1; k < gains.size(); ++k) {
    largest_difference =
        std::max(largest_difference, cv::norm(gains[k] - gains[0]));
  }
  EXPECT_GT(largest_difference, 0.2);
  // Outside the mesh-coloured surfaces nothing changes: the pixels without
  // depth show the backdrop, the same in both.
  const cv::Mat no_depth = before.depth_mm == 0;
  cv::Mat difference;
  cv::absdiff(before.rgb, after.rgb, difference);
  cv::Mat changed;
  cv::cvtColor(difference, changed, cv::COLOR_BGR2GRAY);
  EXPECT_EQ(cv::countNonZero(changed & no_depth), 0);
}

TEST(DatasetGenerator, RejectsBadSettings) {
  GeneratorConfig config = TinyConfig();
  config.obj_ids = {99};
  EXPECT_THROW(GenerateTestSplit(config, OutputDir("bad"), Rng(1)), Error);
  config = TinyConfig();
  config.images_per_scene = 0;
  EXPECT_THROW(GenerateTestSplit(config, OutputDir("bad"), Rng(1)), Error);
  config = TinyConfig();
  config.texture_paths = {"/nonexistent/photos"};
  EXPECT_THROW(GenerateTestSplit(config, OutputDir("bad"), Rng(1)), Error);
  config = TinyConfig();
  config.color.min_saturation_scale = 1.5;
  EXPECT_THROW(GenerateTestSplit(config, OutputDir("bad"), Rng(1)), Error);
  for (const double sigma : {-0.1, 1.5, std::nan("")}) {
    config = TinyConfig();
    config.object_color_gain_sigma = sigma;
    EXPECT_THROW(GenerateTestSplit(config, OutputDir("bad"), Rng(1)), Error)
        << sigma;
  }
  config = TinyConfig();
  config.models_root = "/nonexistent";
  EXPECT_THROW(GenerateTrainSplit(config, OutputDir("bad"), Rng(1)), Error);
}

}  // namespace
}  // namespace posesynth
