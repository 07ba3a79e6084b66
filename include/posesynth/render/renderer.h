#pragma once

#include <Eigen/Core>
#include <memory>
#include <opencv2/core.hpp>
#include <vector>

#include "posesynth/core/camera.h"
#include "posesynth/core/pose.h"
#include "posesynth/io/mesh.h"

namespace posesynth {

// What one render pass produces, all images of the same size:
//   depth_mm            CV_32FC1, z of the front-most surface in mm, 0 = none
//   object_coordinates  CV_32FC3, that surface point in its object's frame, mm
//   label               CV_16UC1, the RenderObject::label of the front-most
//                       object, 0 = background
//   color               CV_8UC3 BGR, vertex colours, Lambert + ambient shading
struct RenderOutput {
  cv::Mat depth_mm;
  cv::Mat object_coordinates_mm;
  cv::Mat label;
  cv::Mat color;
};

// A square or rectangular part of the image plane, in pixel coordinates of
// the full camera image (top-left corner x0, y0; integer coordinates are
// pixel centres, so the window covers [x0 - 0.5, x0 - 0.5 + width] etc.),
// rendered into an output of output_width x output_height pixels.
struct RenderWindow {
  double x0 = 0.0;
  double y0 = 0.0;
  double width = 0.0;
  double height = 0.0;
  int output_width = 0;
  int output_height = 0;
};

struct RenderObject {
  int mesh_id = -1;  // from Renderer::AddMesh
  Pose pose;         // object to camera
  uint16_t label = 1;
};

struct ShadingOptions {
  Eigen::Vector3d light_direction_camera =
      Eigen::Vector3d(0, 0, 1);  // towards the light
  double ambient = 0.4;
  double diffuse = 0.6;
};

// An off-screen OSMesa (llvmpipe) renderer. It owns one OpenGL context and
// must be used from one thread at a time; make one renderer per thread.
// Near/far planes: 10 mm and 10 m.
class Renderer {
 public:
  // max_width x max_height bounds every output size. Throws posesynth::Error
  // when no OSMesa context can be created.
  Renderer(int max_width, int max_height);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Uploads a mesh; returns its id for RenderObject::mesh_id.
  int AddMesh(const Mesh& mesh);

  RenderOutput Render(const Camera& camera,
                      const std::vector<RenderObject>& objects,
                      const ShadingOptions& shading = ShadingOptions());
  RenderOutput RenderCrop(const Camera& camera,
                          const std::vector<RenderObject>& objects,
                          const RenderWindow& window,
                          const ShadingOptions& shading = ShadingOptions());

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace posesynth
