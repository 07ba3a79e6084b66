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
//   depth_mm            CV_32FC1, z of the front-most surface in the camera
//                       frame in mm (the linear z, not the z-buffer), 0 = none
//   object_coordinates  CV_32FC3, that surface point in its object's frame, mm
//                       (negative values are kept), (0, 0, 0) = none
//   label               CV_16UC1, the RenderObject::label of the front-most
//                       object, 0 = background
//   color               CV_8UC3 BGR, vertex colours, Lambert + ambient shading
// Row 0 is the top of the image (OpenCV's order).
struct RenderOutput {
  cv::Mat depth_mm;
  cv::Mat object_coordinates_mm;
  cv::Mat label;
  cv::Mat color;
};

// A square or rectangular part of the image plane, in pixel coordinates of
// the full camera image (top-left corner x0, y0; integer coordinates are
// pixel centres, so the window covers [x0 - 0.5, x0 - 0.5 + width] etc.),
// rendered into an output of output_width x output_height pixels. Output
// pixel (col, row) shows the scene at the image point
//   x = x0 - 0.5 + (col + 0.5) * width / output_width,
//   y = y0 - 0.5 + (row + 0.5) * height / output_height,
// the points at which energy/window.h's CutOut samples an observed image.
// A window may reach beyond the camera's image; the scene is rendered there
// too.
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

// One directional light: the direction from the surface towards it, in the
// camera frame (normalised by the renderer), and its diffuse strength per
// channel (R, G, B): unequal channels give a coloured light.
struct DirectionalLight {
  Eigen::Vector3d direction_camera = Eigen::Vector3d(0, 0, -1);
  Eigen::Vector3d rgb = Eigen::Vector3d::Constant(0.6);
};

// Shaded colour, per channel c of R, G, B:
//   colour_c = vertex_c * (ambient_c + sum_k rgb_kc max(0, n . l_k)),
// clamped to [0, 1], with n the surface normal in the camera frame turned to
// face the camera (surfaces are two-sided) and l_k the lights' directions.
// The default is one white light at the camera (camera z points into the
// scene) over a white ambient term.
struct ShadingOptions {
  static constexpr int kMaxLights = 4;
  Eigen::Vector3d ambient_rgb = Eigen::Vector3d::Constant(0.4);
  std::vector<DirectionalLight> lights = {DirectionalLight()};
};

// An off-screen OSMesa (llvmpipe) renderer: an OpenGL 3.3+ core context with
// one framebuffer object of max_width x max_height, and one shader program
// that writes depth, object coordinates, label and colour in a single pass.
//
// Projection: the camera point X = (x, y, z) is drawn where posesynth's
// Camera projects it, u = fx x / z + cx, v = fy y / z + cy, and OpenGL
// samples every output pixel at its centre, so a surface point seen in
// pixel (col, row) of a full render projects to exactly (col, row); see
// RenderWindow for crop windows. Clip space, with the window
// [x0 - 0.5, x0 - 0.5 + w] x [y0 - 0.5, y0 - 0.5 + h], near n and far f:
//   x_clip = 2 fx / w x + (2 (cx - x0 + 0.5) / w - 1) z
//   y_clip = 2 fy / h y + (2 (cy - y0 + 0.5) / h - 1) z
//   z_clip = (f + n) / (f - n) z - 2 f n / (f - n),   w_clip = z.
// y is not negated, so OpenGL's bottom row is image row 0 and read-back
// needs no flip. Near/far planes: 10 mm and 10 m; surfaces outside are
// clipped, so a pose behind the camera renders nothing. The depth test keeps
// the front-most surface; no face is culled (scans are not always closed).
//
// Threads: the context is made current in every public call, so several
// renderers may share a thread; one renderer must be used by one thread at a
// time, and several renderers may render in several threads at once. The
// environment variable LP_NUM_THREADS, read once when the first renderer of
// the process is created, sets llvmpipe's rasteriser threads (0 = rasterise
// on the calling thread; by default one per CPU, which then compete with
// other work such as torch's threads; RasterizeOnTheDrawingThread in
// render/rasterizer_threads.h sets 0 for small windows).
//
// Memory: programs that render call ConfigureAllocatorForRendering
// (render/render_allocator.h) at start-up, so that glibc keeps freed memory
// on every thread: llvmpipe allocates its vertex and binning buffers on
// every draw, and mapping and unmapping them made renders of 40k triangles
// six times slower.
//
// Cost grows with the triangle count (DESIGN.md: about 0.12 us per
// triangle); meshes used inside energies should be decimated beforehand
// (io/mesh.h's Decimate). The renderer draws what it is given.
class Renderer {
 public:
  // max_width x max_height bounds every output size. Throws posesynth::Error
  // when no OSMesa context of OpenGL 3.3 core or newer can be created, or the
  // size is not positive or too large for the implementation.
  Renderer(int max_width, int max_height);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Uploads a mesh; returns its id for RenderObject::mesh_id. A mesh without
  // normals gets area-weighted vertex normals, one without colours a uniform
  // grey (0.7). Throws posesynth::Error on an empty mesh, a triangle index
  // out of range, or normals/colours of the wrong count.
  int AddMesh(const Mesh& mesh);

  // The whole camera image, camera.width() x camera.height().
  RenderOutput Render(const Camera& camera,
                      const std::vector<RenderObject>& objects,
                      const ShadingOptions& shading = ShadingOptions());
  // A window of the image plane at the window's output size. Throws
  // posesynth::Error on an empty window (non-positive size, as
  // energy/window.h's ObjectWindow gives for a pose behind the camera), an
  // output larger than max_width x max_height, or an unknown mesh id.
  RenderOutput RenderCrop(const Camera& camera,
                          const std::vector<RenderObject>& objects,
                          const RenderWindow& window,
                          const ShadingOptions& shading = ShadingOptions());

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace posesynth
