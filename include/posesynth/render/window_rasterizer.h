#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "posesynth/core/camera.h"
#include "posesynth/core/pose.h"
#include "posesynth/io/mesh.h"
#include "posesynth/render/renderer.h"

namespace posesynth {

// A CPU rasteriser of one mesh into a small window: the depth, object
// coordinates and label of Renderer::RenderCrop (no colour), pixel for pixel
// under the same conventions, for the energies' windows of about 100-200 px
// a side, where llvmpipe's cost per draw dominates (docs/performance.md:
// a window of a 10k-triangle LM-O mesh in a fraction of llvmpipe's time).
//
// Geometry, as the class comment of Renderer states it: the camera point
// X = R x + t of an object point x lands at the window's output position
//   s_x = (fx X_x / X_z + cx - x0 + 0.5) W / w,
//   s_y = (fy X_y / X_z + cy - y0 + 0.5) H / h      (W x H output, w x h
// the window in image pixels), and output pixel (col, row) is sampled at
// its centre (col + 0.5, row + 0.5); window positions are snapped to
// 1/256 px (as llvmpipe snaps them) and the edge functions computed exactly
// in fixed point. Triangles are clipped in the camera frame against the
// near and far planes, 10 mm and 10 m, and a guard band of 2^20 px. Inside
// a triangle with screen barycentrics b_i, the surface is affine in X and so
//   1 / X_z = sum_i b_i / Z_i,      x = X_z sum_i b_i x_i / Z_i
// (perspective-correct interpolation): the exact camera z and object point
// seen at the pixel centre. The front-most surface is kept (first drawn on
// equal depth, as OpenGL's GL_LESS); a pixel centre on an edge belongs to
// the triangle on whose top or left the edge lies, so that a pixel on an
// edge shared by two triangles is drawn once. A closed, consistently
// oriented mesh (every edge shared by two triangles that run it in
// opposite directions) has its back faces culled: seen from outside, each
// lies behind a front face, so the render is the same at half the
// triangles; any other mesh is drawn two-sided.
//
// One instance per thread: Render reuses its buffers.
class WindowRasterizer {
 public:
  // Copies the mesh's vertices and triangles. Throws posesynth::Error on a
  // mesh without triangles, an index out of range or a vertex that is not
  // finite.
  explicit WindowRasterizer(const Mesh& mesh);

  // The mesh at `pose` in `window`: depth_mm, object_coordinates_mm and label
  // (1 on the object) as Renderer::RenderCrop gives them; color is empty.
  // Throws posesynth::Error on an empty window.
  RenderOutput Render(const Camera& camera, const Pose& pose,
                      const RenderWindow& window);

  int num_triangles() const { return static_cast<int>(triangles_.size()); }
  // Whether the mesh is closed and oriented, and its back faces culled.
  bool culls_back_faces() const { return front_area_sign_ != 0; }

 private:
  // A vertex after the pose: camera point, and for points in front of the
  // near plane their window position (also in 1/256 px, rounded, where it
  // lies in the guard band) and 1 / z.
  struct CameraVertex {
    Eigen::Vector3f camera_mm;
    Eigen::Vector3f object_mm;
    float screen_x, screen_y, inverse_z;
    int32_t fixed_x, fixed_y;
  };

  CameraVertex Project(const Eigen::Vector3f& camera_mm,
                       const Eigen::Vector3f& object_mm) const;
  void RasterizeTriangle(const CameraVertex& a, const CameraVertex& b,
                         const CameraVertex& c, RenderOutput* output) const;
  void RasterizeClipped(const CameraVertex& a, const CameraVertex& b,
                        const CameraVertex& c, RenderOutput* output) const;

  std::vector<Eigen::Vector3f> vertices_mm_;
  std::vector<Eigen::Vector3i> triangles_;
  std::vector<CameraVertex> projected_;  // per vertex, reused

  // The current render's projection: s = (f X / Z + offset) scale.
  float fx_ = 0, fy_ = 0, offset_x_ = 0, offset_y_ = 0;
  float scale_x_ = 0, scale_y_ = 0;
  int width_ = 0, height_ = 0;
  // The sign of a front face's window area on a closed, oriented mesh
  // (culling the others); 0: draw both sides.
  int front_area_sign_ = 0;
};

}  // namespace posesynth
