#include "posesynth/render/window_rasterizer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <unordered_map>

#include "posesynth/core/error.h"

namespace posesynth {
namespace {

// Renderer's clipping planes (renderer.cc), in mm.
constexpr float kNearMm = 10.0f;
constexpr float kFarMm = 10000.0f;
// Window positions are snapped to 1/256 px, as llvmpipe snaps them.
constexpr int kSubpixelBits = 8;
constexpr float kSubpixelsPerPx = 1 << kSubpixelBits;
// Guard band: triangles reaching beyond +-2^20 px are clipped to it. Fixed
// point holds positions up to twice that (the cut points of the clip lie
// on the band to float rounding), below 2^29, so that the edge functions,
// sums of two products of differences below 2^30, fit in int64.
constexpr float kGuardPx = 1 << 20;
constexpr float kFixedLimitPx = 2 * kGuardPx;

// A pixel centre exactly on edge p -> q (interior where the edge function
// is positive, y pointing down) belongs to the triangle when the edge is a
// left edge (interior towards +x) or a horizontal top edge (towards +y).
inline bool OwnsEdge(int64_t px, int64_t py, int64_t qx, int64_t qy) {
  const int64_t dx = qx - px, dy = qy - py;
  return dy < 0 || (dy == 0 && dx > 0);
}

// Whether every directed edge of the mesh appears once and its reverse
// once: a closed surface, consistently oriented.
bool IsClosedAndOriented(const std::vector<Eigen::Vector3i>& triangles) {
  std::unordered_map<uint64_t, int> directed;
  directed.reserve(triangles.size() * 3);
  const auto key = [](int from, int to) {
    return (static_cast<uint64_t>(from) << 32) | static_cast<uint32_t>(to);
  };
  for (const Eigen::Vector3i& t : triangles) {
    for (int k = 0; k < 3; ++k) {
      if (++directed[key(t[k], t[(k + 1) % 3])] > 1) return false;
    }
  }
  for (const auto& entry : directed) {
    const int from = static_cast<int>(entry.first >> 32);
    const int to = static_cast<int>(entry.first & 0xffffffffu);
    if (!directed.count(key(to, from))) return false;
  }
  return true;
}

// Six times the signed volume the triangles enclose.
double SignedVolume6(const std::vector<Eigen::Vector3f>& vertices,
                     const std::vector<Eigen::Vector3i>& triangles) {
  double volume = 0.0;
  for (const Eigen::Vector3i& t : triangles) {
    volume += vertices[t[0]].cast<double>().dot(
        vertices[t[1]].cast<double>().cross(vertices[t[2]].cast<double>()));
  }
  return volume;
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
  if (IsClosedAndOriented(triangles_)) {
    const double volume = SignedVolume6(vertices_mm_, triangles_);
    if (volume != 0) front_area_sign_ = volume > 0 ? -1 : 1;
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
  const auto fixed = [](float px) {  // to nearest, halves away from 0
    if (!(std::abs(px) < kFixedLimitPx)) return int32_t{0};
    const float subpixels = px * kSubpixelsPerPx;
    return static_cast<int32_t>(subpixels + (subpixels < 0 ? -0.5f : 0.5f));
  };
  v.fixed_x = fixed(v.screen_x);
  v.fixed_y = fixed(v.screen_y);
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
  const auto in_guard_band = [](const CameraVertex& v) {
    return std::abs(v.screen_x) < kGuardPx && std::abs(v.screen_y) < kGuardPx;
  };
  for (const Eigen::Vector3i& t : triangles_) {
    const CameraVertex& a = projected_[t[0]];
    const CameraVertex& b = projected_[t[1]];
    const CameraVertex& c = projected_[t[2]];
    const float min_z =
        std::min({a.camera_mm.z(), b.camera_mm.z(), c.camera_mm.z()});
    const float max_z =
        std::max({a.camera_mm.z(), b.camera_mm.z(), c.camera_mm.z()});
    if (max_z < kNearMm || min_z > kFarMm) continue;
    if (min_z < kNearMm || max_z > kFarMm || !in_guard_band(a) ||
        !in_guard_band(b) || !in_guard_band(c)) {
      RasterizeClipped(a, b, c, &output);
    } else {
      RasterizeTriangle(a, b, c, &output);
    }
  }
  return output;
}

// Sutherland-Hodgman in the camera frame against z >= near, z <= far and
// the guard band's four planes |s_x|, |s_y| <= G, each linear in X there
// (G Z +- (f X + offset Z) scale >= 0), so that the cut points and their
// attributes are exact; then a fan.
void WindowRasterizer::RasterizeClipped(const CameraVertex& a,
                                        const CameraVertex& b,
                                        const CameraVertex& c,
                                        RenderOutput* output) const {
  // Plane k keeps n_k . X + d_k >= 0.
  const std::array<Eigen::Vector4f, 6> planes = {
      Eigen::Vector4f(0, 0, 1, -kNearMm),
      Eigen::Vector4f(0, 0, -1, kFarMm),
      Eigen::Vector4f(fx_ * scale_x_, 0, offset_x_ * scale_x_ + kGuardPx, 0),
      Eigen::Vector4f(-fx_ * scale_x_, 0, kGuardPx - offset_x_ * scale_x_, 0),
      Eigen::Vector4f(0, fy_ * scale_y_, offset_y_ * scale_y_ + kGuardPx, 0),
      Eigen::Vector4f(0, -fy_ * scale_y_, kGuardPx - offset_y_ * scale_y_, 0)};
  // A triangle cut by six planes has at most 9 corners.
  std::array<CameraVertex, 12> polygon = {a, b, c};
  std::array<CameraVertex, 12> clipped;
  int size = 3;
  for (const Eigen::Vector4f& plane : planes) {
    const auto distance = [&plane](const CameraVertex& v) {
      return plane.head<3>().dot(v.camera_mm) + plane[3];
    };
    int out = 0;
    for (int i = 0; i < size; ++i) {
      const CameraVertex& p = polygon[i];
      const CameraVertex& q = polygon[(i + 1) % size];
      const float dp = distance(p);
      const float dq = distance(q);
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

// Edge functions in fixed point, exact: with window positions p snapped to
// 1/256 px, w_k(x) = (q - p) x (x - p) for the edge p -> q opposite vertex
// k is twice the signed area of (p, q, x), an integer, stepped by a constant
// from pixel to pixel; they decide coverage.
void WindowRasterizer::RasterizeTriangle(const CameraVertex& a,
                                         const CameraVertex& b0,
                                         const CameraVertex& c0,
                                         RenderOutput* output) const {
  const int64_t ax = a.fixed_x, ay = a.fixed_y;
  int64_t bx = b0.fixed_x, by = b0.fixed_y;
  int64_t cx = c0.fixed_x, cy = c0.fixed_y;

  // Pixel centres (col + 0.5) 256 within the triangle's box and the window.
  constexpr int64_t kHalf = 1 << (kSubpixelBits - 1);
  const auto first_centre = [](int64_t min_fixed) {  // ceil((v - half) / 256)
    return static_cast<int>(-((kHalf - min_fixed) >> kSubpixelBits));
  };
  const auto last_centre = [](int64_t max_fixed) {  // floor((v - half) / 256)
    return static_cast<int>((max_fixed - kHalf) >> kSubpixelBits);
  };
  const int col0 = std::max(0, first_centre(std::min({ax, bx, cx})));
  const int col1 = std::min(width_ - 1, last_centre(std::max({ax, bx, cx})));
  const int row0 = std::max(0, first_centre(std::min({ay, by, cy})));
  const int row1 = std::min(height_ - 1, last_centre(std::max({ay, by, cy})));
  if (col0 > col1 || row0 > row1) return;

  int64_t area = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
  if (area == 0) return;
  // A closed mesh's back faces are hidden behind its front faces: culled.
  if (front_area_sign_ != 0 && (area > 0) != (front_area_sign_ > 0)) return;
  // Orient the triangle so that its interior is w > 0.
  const bool flip = area < 0;
  const CameraVertex& b = flip ? c0 : b0;
  const CameraVertex& c = flip ? b0 : c0;
  if (flip) {
    std::swap(bx, cx);
    std::swap(by, cy);
    area = -area;
  }

  // w_k = A_k x + B_k y + C_k at (x, y) = the first pixel centre; a pixel
  // on an edge the triangle does not own is outside (w - 1 < 0).
  struct EdgeFunction {
    int64_t step_x, step_y, at_origin, bias;
  };
  const auto edge = [&](int64_t px, int64_t py, int64_t qx, int64_t qy) {
    const int64_t x = int64_t{col0} * (int64_t{1} << kSubpixelBits) + kHalf;
    const int64_t y = int64_t{row0} * (int64_t{1} << kSubpixelBits) + kHalf;
    EdgeFunction e;
    e.step_x = -(qy - py) * (int64_t{1} << kSubpixelBits);
    e.step_y = (qx - px) * (int64_t{1} << kSubpixelBits);
    e.at_origin = (qx - px) * (y - py) - (qy - py) * (x - px);
    e.bias = OwnsEdge(px, py, qx, qy) ? 0 : 1;
    return e;
  };
  const EdgeFunction ea = edge(bx, by, cx, cy);
  const EdgeFunction eb = edge(cx, cy, ax, ay);
  const EdgeFunction ec = edge(ax, ay, bx, by);

  // The barycentrics b_k(x, y) = P_k . (x, y, 1), from the unsnapped
  // positions as llvmpipe interpolates (the snapped ones where a sliver's
  // unsnapped area has another sign).
  double pax = a.screen_x, pay = a.screen_y, pbx = b.screen_x, pby = b.screen_y,
         pcx = c.screen_x, pcy = c.screen_y;
  if (!((pbx - pax) * (pcy - pay) - (pby - pay) * (pcx - pax) > 0)) {
    const double unit = 1.0 / kSubpixelsPerPx;
    pax = ax * unit, pay = ay * unit, pbx = bx * unit, pby = by * unit;
    pcx = cx * unit, pcy = cy * unit;
  }
  const double inverse_plane_area =
      1.0 / ((pbx - pax) * (pcy - pay) - (pby - pay) * (pcx - pax));
  const auto barycentric = [inverse_plane_area](double px, double py, double qx,
                                                double qy) {
    return Eigen::Vector3d(
        -(qy - py) * inverse_plane_area, (qx - px) * inverse_plane_area,
        ((qy - py) * px - (qx - px) * py) * inverse_plane_area);
  };
  const Eigen::Vector3d plane_a = barycentric(pbx, pby, pcx, pcy);
  const Eigen::Vector3d plane_b = barycentric(pcx, pcy, pax, pay);
  const Eigen::Vector3d plane_c = barycentric(pax, pay, pbx, pby);

  const float iza = a.inverse_z, izb = b.inverse_z, izc = c.inverse_z;
  const Eigen::Vector3f object_a = a.object_mm * iza;
  const Eigen::Vector3f object_b = b.object_mm * izb;
  const Eigen::Vector3f object_c = c.object_mm * izc;

  int64_t wa_row = ea.at_origin - ea.bias, wb_row = eb.at_origin - eb.bias,
          wc_row = ec.at_origin - ec.bias;
  for (int row = row0; row <= row1; ++row) {
    float* depth = output->depth_mm.ptr<float>(row);
    cv::Vec3f* coordinates = output->object_coordinates_mm.ptr<cv::Vec3f>(row);
    uint16_t* label = output->label.ptr<uint16_t>(row);
    const double y = row + 0.5;
    const double la_row = plane_a[1] * y + plane_a[2];
    const double lb_row = plane_b[1] * y + plane_b[2];
    const double lc_row = plane_c[1] * y + plane_c[2];
    int64_t wa = wa_row, wb = wb_row, wc = wc_row;
    for (int col = col0; col <= col1; ++col) {
      if ((wa | wb | wc) >= 0) {
        const double x = col + 0.5;
        const float la = static_cast<float>(la_row + plane_a[0] * x);
        const float lb = static_cast<float>(lb_row + plane_b[0] * x);
        const float lc = static_cast<float>(lc_row + plane_c[0] * x);
        const float z = 1.0f / (la * iza + lb * izb + lc * izc);
        if (label[col] == 0 || z < depth[col]) {
          const Eigen::Vector3f object =
              (la * object_a + lb * object_b + lc * object_c) * z;
          depth[col] = z;
          coordinates[col] = cv::Vec3f(object.x(), object.y(), object.z());
          label[col] = 1;
        }
      }
      wa += ea.step_x;
      wb += eb.step_x;
      wc += ec.step_x;
    }
    wa_row += ea.step_y;
    wb_row += eb.step_y;
    wc_row += ec.step_y;
  }
}

}  // namespace posesynth
