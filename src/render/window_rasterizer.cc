#include "posesynth/render/window_rasterizer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "posesynth/core/error.h"

namespace posesynth {
namespace {

// Renderer's clipping planes (renderer.cc), in mm.
constexpr float kNearMm = 10.0f;
constexpr float kFarMm = 10000.0f;

// Twice the signed area of (a, b, p): positive on one side of a -> b.
inline float Edge(float ax, float ay, float bx, float by, float px, float py) {
  return (bx - ax) * (py - ay) - (by - ay) * (px - ax);
}

// Whether a pixel centre exactly on edge a -> b belongs to the triangle
// (interior where Edge > 0, y pointing down): the edge is a left edge
// (interior towards +x) or a horizontal top edge (interior towards +y).
inline bool OwnsEdge(float ax, float ay, float bx, float by) {
  const float dx = bx - ax, dy = by - ay;
  return dy < 0 || (dy == 0 && dx > 0);
}

}  // namespace

WindowRasterizer::WindowRasterizer(const Mesh& mesh)
    : vertices_mm_(mesh.vertices_mm), triangles_(mesh.triangles) {
  if (triangles_.empty()) {
    throw Error("WindowRasterizer: the mesh has no triangles");
  }
  const int num_vertices = static_cast<int>(vertices_mm_.size());
  for (const Eigen::Vector3i& t : triangles_) {
    if (t.minCoeff() < 0 || t.maxCoeff() >= num_vertices) {
      throw Error("WindowRasterizer: a triangle's vertex index is out of [0, " +
                  std::to_string(num_vertices) + ")");
    }
  }
  for (const Eigen::Vector3f& v : vertices_mm_) {
    if (!v.allFinite()) {
      throw Error("WindowRasterizer: the mesh has a vertex that is not finite");
    }
  }
  projected_.resize(vertices_mm_.size());
}

WindowRasterizer::CameraVertex WindowRasterizer::Project(
    const Eigen::Vector3f& camera_mm, const Eigen::Vector3f& object_mm) const {
  CameraVertex v;
  v.camera_mm = camera_mm;
  v.object_mm = object_mm;
  v.inverse_z = camera_mm.z() > 0 ? 1.0f / camera_mm.z() : 0.0f;
  v.screen_x = (fx_ * camera_mm.x() * v.inverse_z + offset_x_) * scale_x_;
  v.screen_y = (fy_ * camera_mm.y() * v.inverse_z + offset_y_) * scale_y_;
  return v;
}

RenderOutput WindowRasterizer::Render(const Camera& camera, const Pose& pose,
                                      const RenderWindow& window) {
  if (window.output_width <= 0 || window.output_height <= 0 ||
      !(window.width > 0) || !(window.height > 0)) {
    throw Error("WindowRasterizer: empty window (" +
                std::to_string(window.output_width) + "x" +
                std::to_string(window.output_height) + " px)");
  }
  width_ = window.output_width;
  height_ = window.output_height;
  fx_ = static_cast<float>(camera.fx());
  fy_ = static_cast<float>(camera.fy());
  offset_x_ = static_cast<float>(camera.cx() - window.x0 + 0.5);
  offset_y_ = static_cast<float>(camera.cy() - window.y0 + 0.5);
  scale_x_ = static_cast<float>(window.output_width / window.width);
  scale_y_ = static_cast<float>(window.output_height / window.height);

  RenderOutput output;
  output.depth_mm = cv::Mat::zeros(height_, width_, CV_32FC1);
  output.object_coordinates_mm = cv::Mat::zeros(height_, width_, CV_32FC3);
  output.label = cv::Mat::zeros(height_, width_, CV_16UC1);

  const Eigen::Matrix3f rotation = pose.rotation().cast<float>();
  const Eigen::Vector3f translation = pose.translation_mm().cast<float>();
  for (size_t i = 0; i < vertices_mm_.size(); ++i) {
    projected_[i] =
        Project(rotation * vertices_mm_[i] + translation, vertices_mm_[i]);
  }
  for (const Eigen::Vector3i& t : triangles_) {
    const CameraVertex& a = projected_[t[0]];
    const CameraVertex& b = projected_[t[1]];
    const CameraVertex& c = projected_[t[2]];
    const float min_z =
        std::min({a.camera_mm.z(), b.camera_mm.z(), c.camera_mm.z()});
    const float max_z =
        std::max({a.camera_mm.z(), b.camera_mm.z(), c.camera_mm.z()});
    if (max_z < kNearMm || min_z > kFarMm) continue;
    if (min_z < kNearMm || max_z > kFarMm) {
      RasterizeClipped(a, b, c, &output);
    } else {
      RasterizeTriangle(a, b, c, &output);
    }
  }
  return output;
}

// Sutherland-Hodgman against z >= near and z <= far in the camera frame
// (attributes are affine there, so the cut points are exact), then a fan.
void WindowRasterizer::RasterizeClipped(const CameraVertex& a,
                                        const CameraVertex& b,
                                        const CameraVertex& c,
                                        RenderOutput* output) const {
  // A triangle cut by two planes has at most 5 corners.
  std::array<CameraVertex, 8> polygon = {a, b, c};
  std::array<CameraVertex, 8> clipped;
  int size = 3;
  for (const float sign : {1.0f, -1.0f}) {
    const float plane = sign > 0 ? kNearMm : kFarMm;
    // Inside where sign (z - plane) >= 0.
    int out = 0;
    for (int i = 0; i < size; ++i) {
      const CameraVertex& p = polygon[i];
      const CameraVertex& q = polygon[(i + 1) % size];
      const float dp = sign * (p.camera_mm.z() - plane);
      const float dq = sign * (q.camera_mm.z() - plane);
      if (dp >= 0) clipped[out++] = p;
      if ((dp >= 0) != (dq >= 0)) {
        const float s = dp / (dp - dq);
        clipped[out++] = Project(p.camera_mm + s * (q.camera_mm - p.camera_mm),
                                 p.object_mm + s * (q.object_mm - p.object_mm));
      }
    }
    size = out;
    if (size < 3) return;
    polygon = clipped;
  }
  for (int i = 1; i + 1 < size; ++i) {
    RasterizeTriangle(polygon[0], polygon[i], polygon[i + 1], output);
  }
}

void WindowRasterizer::RasterizeTriangle(const CameraVertex& a,
                                         const CameraVertex& b0,
                                         const CameraVertex& c0,
                                         RenderOutput* output) const {
  float area = Edge(a.screen_x, a.screen_y, b0.screen_x, b0.screen_y,
                    c0.screen_x, c0.screen_y);
  if (!(std::abs(area) > 0)) return;  // degenerate, or not finite
  // Two-sided: orient every triangle so that its interior is Edge > 0.
  const bool flip = area < 0;
  const CameraVertex& b = flip ? c0 : b0;
  const CameraVertex& c = flip ? b0 : c0;
  area = std::abs(area);

  // Pixel centres col + 0.5 within the triangle's box and the window.
  const float min_x = std::min({a.screen_x, b.screen_x, c.screen_x});
  const float max_x = std::max({a.screen_x, b.screen_x, c.screen_x});
  const float min_y = std::min({a.screen_y, b.screen_y, c.screen_y});
  const float max_y = std::max({a.screen_y, b.screen_y, c.screen_y});
  const int col0 = std::max(0, static_cast<int>(std::ceil(min_x - 0.5f)));
  const int col1 =
      std::min(width_ - 1, static_cast<int>(std::floor(max_x - 0.5f)));
  const int row0 = std::max(0, static_cast<int>(std::ceil(min_y - 0.5f)));
  const int row1 =
      std::min(height_ - 1, static_cast<int>(std::floor(max_y - 0.5f)));
  if (col0 > col1 || row0 > row1) return;

  // Edge k lies opposite vertex k; its barycentric weight is Edge_k / area.
  const bool owns_a = OwnsEdge(b.screen_x, b.screen_y, c.screen_x, c.screen_y);
  const bool owns_b = OwnsEdge(c.screen_x, c.screen_y, a.screen_x, a.screen_y);
  const bool owns_c = OwnsEdge(a.screen_x, a.screen_y, b.screen_x, b.screen_y);
  const float inverse_area = 1.0f / area;
  const Eigen::Vector3f object_a = a.object_mm * a.inverse_z;
  const Eigen::Vector3f object_b = b.object_mm * b.inverse_z;
  const Eigen::Vector3f object_c = c.object_mm * c.inverse_z;

  for (int row = row0; row <= row1; ++row) {
    const float y = row + 0.5f;
    float* depth = output->depth_mm.ptr<float>(row);
    cv::Vec3f* coordinates = output->object_coordinates_mm.ptr<cv::Vec3f>(row);
    uint16_t* label = output->label.ptr<uint16_t>(row);
    for (int col = col0; col <= col1; ++col) {
      const float x = col + 0.5f;
      const float wa =
          Edge(b.screen_x, b.screen_y, c.screen_x, c.screen_y, x, y);
      const float wb =
          Edge(c.screen_x, c.screen_y, a.screen_x, a.screen_y, x, y);
      const float wc =
          Edge(a.screen_x, a.screen_y, b.screen_x, b.screen_y, x, y);
      if (wa < 0 || wb < 0 || wc < 0) continue;
      if ((wa == 0 && !owns_a) || (wb == 0 && !owns_b) ||
          (wc == 0 && !owns_c)) {
        continue;
      }
      const float la = wa * inverse_area, lb = wb * inverse_area,
                  lc = wc * inverse_area;
      const float inverse_z =
          la * a.inverse_z + lb * b.inverse_z + lc * c.inverse_z;
      const float z = 1.0f / inverse_z;
      if (label[col] != 0 && !(z < depth[col])) continue;
      const Eigen::Vector3f object =
          (la * object_a + lb * object_b + lc * object_c) * z;
      depth[col] = z;
      coordinates[col] = cv::Vec3f(object.x(), object.y(), object.z());
      label[col] = 1;
    }
  }
}

}  // namespace posesynth
