#include "image_rendering.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>

#include "posesynth/io/image_io.h"
#include "posesynth/synth/color_noise.h"
#include "posesynth/synth/kinect_noise.h"

namespace posesynth {
namespace generation {

namespace {

// The box [x, y, w, h] of the pixels where mask is set; -1s when empty.
std::array<int, 4> MaskBox(const cv::Mat& mask) {
  if (cv::countNonZero(mask) == 0) return {-1, -1, -1, -1};
  const cv::Rect r = cv::boundingRect(mask);
  return {r.x, r.y, r.width, r.height};
}

// BOP's bbox_obj: the box of the whole projected silhouette, including what
// lies outside the image (the extremes of the projected vertices in front of
// the camera, rounded to pixel centres).
std::array<int, 4> ProjectedBox(const Mesh& mesh, const Pose& pose,
                                const Camera& camera) {
  double u0 = 1e30, v0 = 1e30, u1 = -1e30, v1 = -1e30;
  for (const Eigen::Vector3f& v : mesh.vertices_mm) {
    const Eigen::Vector3d p = pose * v.cast<double>();
    if (p.z() <= 10.0) continue;
    const Eigen::Vector2d uv = camera.Project(p);
    u0 = std::min(u0, uv.x());
    v0 = std::min(v0, uv.y());
    u1 = std::max(u1, uv.x());
    v1 = std::max(v1, uv.y());
  }
  if (u0 > u1) return {-1, -1, -1, -1};
  const int x0 = static_cast<int>(std::lround(u0));
  const int y0 = static_cast<int>(std::lround(v0));
  return {x0, y0, static_cast<int>(std::lround(u1)) - x0 + 1,
          static_cast<int>(std::lround(v1)) - y0 + 1};
}

// A smooth random colour image for pixels where nothing was rendered.
cv::Mat RandomBackdrop(int width, int height, Rng& rng) {
  cv::Mat small(std::max(2, height / 24), std::max(2, width / 24), CV_8UC3);
  for (int y = 0; y < small.rows; ++y) {
    for (int x = 0; x < small.cols; ++x) {
      small.at<cv::Vec3b>(y, x) =
          cv::Vec3b(rng.UniformInt(0, 255), rng.UniformInt(0, 255),
                    rng.UniformInt(0, 255));
    }
  }
  cv::Mat out;
  cv::resize(small, out, cv::Size(width, height), 0, 0, cv::INTER_CUBIC);
  return out;
}

std::string ImageName(const std::string& dir, int im_id) {
  char name[32];
  std::snprintf(name, sizeof(name), "/%06d.png", im_id);
  return dir + name;
}

std::string MaskName(const std::string& dir, int im_id, int instance) {
  char name[40];
  std::snprintf(name, sizeof(name), "/%06d_%06d.png", im_id, instance);
  return dir + name;
}

// Scales the colour of every placement that shows its mesh's own colours
// by a gain per channel, g_c = exp(N(0, sigma)). Shading is linear in the
// vertex colour, so this is the render of vertex colours scaled by g.
void TintMeshColors(const ImagePlan& plan, const cv::Mat& label, double sigma,
                    Rng& rng, cv::Mat* color) {
  for (const Placement& p : plan.placements) {
    if (p.texture >= 0) continue;
    cv::Scalar gain;
    for (int c = 0; c < 3; ++c) gain[c] = std::exp(rng.Gaussian(0.0, sigma));
    const cv::Mat mask = label == p.label;
    const cv::Rect box = cv::boundingRect(mask);
    if (box.empty()) continue;
    cv::Mat tinted;
    (*color)(box).convertTo(tinted, CV_32FC3);
    cv::multiply(tinted, gain, tinted);
    tinted.convertTo(tinted, CV_8UC3);  // rounded, clamped to 0..255
    tinted.copyTo((*color)(box), mask(box));
  }
}

}  // namespace

std::string SceneDir(const std::string& root, const std::string& split,
                     int scene_id) {
  char name[16];
  std::snprintf(name, sizeof(name), "%06d", scene_id);
  return root + "/" + split + "/" + name;
}

ImageRecord RenderImage(const GeneratorConfig& config,
                        const MeshLibrary& library,
                        const std::vector<int>& mesh_ids, Renderer& renderer,
                        const ImagePlan& plan, const std::string& scene_dir,
                        Rng& rng) {
  const Camera& camera = config.camera;
  std::vector<RenderObject> objects;
  for (const Placement& p : plan.placements) {
    objects.push_back({mesh_ids[p.library_index], p.pose, p.label});
  }
  const ShadingOptions shading = RandomShading(config.color, rng);
  RenderOutput scene = renderer.Render(camera, objects, shading);

  // Depth as the sensor measures it.
  cv::Mat depth_mm;
  if (config.depth_noise) {
    const KinectNoiseModel kinect(config.kinect);
    std::vector<RenderObject> from_projector = objects;
    for (RenderObject& o : from_projector) {
      o.pose = kinect.ProjectorFromCamera() * o.pose;
    }
    const cv::Mat projector_depth =
        renderer.Render(camera, from_projector, shading).depth_mm;
    const cv::Mat shadow =
        kinect.ShadowMask(scene.depth_mm, projector_depth, camera);
    depth_mm = kinect.Apply(scene.depth_mm, shadow, camera, rng);
  } else {
    depth_mm = scene.depth_mm.clone();
    depth_mm.setTo(0.0f, depth_mm > config.kinect.max_range_mm);
  }

  // Colour: rendered surfaces (photographs on the white ones, the others
  // tinted) over a random backdrop, then the sensor.
  for (const Placement& p : plan.placements) {
    if (p.texture < 0) continue;
    library.textures->Apply(p.texture, p.texture_mm, p.albedo,
                            scene.object_coordinates_mm, scene.label == p.label,
                            &scene.color);
  }
  cv::Mat rgb = library.textures
                    ? library.textures->RandomBackdrop(camera.width(),
                                                       camera.height(), rng)
                    : RandomBackdrop(camera.width(), camera.height(), rng);
  if (config.object_color_gain_sigma > 0) {
    TintMeshColors(plan, scene.label, config.object_color_gain_sigma, rng,
                   &scene.color);
  }
  scene.color.copyTo(rgb, scene.depth_mm > 0);
  if (config.color_noise) rgb = ApplyColorNoise(rgb, config.color, rng);
  WriteColorImage(ImageName(scene_dir + "/rgb", plan.im_id), rgb);
  WriteDepthImage(ImageName(scene_dir + "/depth", plan.im_id), depth_mm,
                  config.depth_scale);

  ImageRecord record;
  for (int i = 0; i < plan.num_instances; ++i) {
    const Placement& p = plan.placements[i];
    const RenderOutput alone = renderer.Render(camera, {objects[i]}, shading);
    const cv::Mat mask = alone.label > 0;
    const cv::Mat mask_visib = scene.label == p.label;
    WriteMaskImage(MaskName(scene_dir + "/mask", plan.im_id, i), mask);
    WriteMaskImage(MaskName(scene_dir + "/mask_visib", plan.im_id, i),
                   mask_visib);
    InstanceInfo info;
    info.bbox_obj =
        ProjectedBox(library.meshes[p.library_index].mesh, p.pose, camera);
    info.bbox_visib = MaskBox(mask_visib);
    info.px_count_all = cv::countNonZero(mask);
    info.px_count_valid = cv::countNonZero(cv::Mat(mask & (depth_mm > 0)));
    info.px_count_visib = cv::countNonZero(mask_visib);
    info.visib_fract = info.px_count_all > 0
                           ? double(info.px_count_visib) / info.px_count_all
                           : 0.0;
    record.gt.push_back({library.meshes[p.library_index].obj_id, p.pose});
    record.info.push_back(info);
  }
  return record;
}

}  // namespace generation
}  // namespace posesynth
