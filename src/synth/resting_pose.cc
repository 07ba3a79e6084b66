#include "posesynth/synth/resting_pose.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "posesynth/core/error.h"

namespace posesynth {

Eigen::Vector3d CenterOfMass(const Mesh& mesh) {
  if (mesh.vertices_mm.empty()) throw Error("CenterOfMass: empty mesh");
  double volume = 0.0;
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3d a = mesh.vertices_mm[t[0]].cast<double>();
    const Eigen::Vector3d b = mesh.vertices_mm[t[1]].cast<double>();
    const Eigen::Vector3d c = mesh.vertices_mm[t[2]].cast<double>();
    const double v = a.dot(b.cross(c)) / 6.0;  // signed tetrahedron volume
    volume += v;
    moment += v * (a + b + c) / 4.0;
  }
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3f& p : mesh.vertices_mm) mean += p.cast<double>();
  mean /= static_cast<double>(mesh.vertices_mm.size());
  double extent = 0.0;
  for (const Eigen::Vector3f& p : mesh.vertices_mm) {
    extent = std::max(extent, (p.cast<double>() - mean).norm());
  }
  // A closed mesh encloses a volume comparable to its extent cubed.
  if (std::abs(volume) < 1e-6 * extent * extent * extent) return mean;
  return moment / volume;
}

Eigen::Matrix3d RestingRotation(const Mesh& mesh,
                                const Eigen::Vector3d& center_of_mass,
                                const Eigen::Matrix3d& initial,
                                double contact_tolerance_mm) {
  if (mesh.vertices_mm.size() < 3)
    throw Error("RestingRotation: mesh too small");
  // A strided subset of at most 4000 vertices bounds the cost; the hull of
  // a scanned model is sampled densely enough by it.
  const size_t stride = std::max<size_t>(1, mesh.vertices_mm.size() / 4000);
  std::vector<Eigen::Vector3d> points;
  for (size_t i = 0; i < mesh.vertices_mm.size(); i += stride) {
    points.push_back(mesh.vertices_mm[i].cast<double>());
  }
  Eigen::Matrix3d rotation = initial;
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  for (int iteration = 0; iteration < 200; ++iteration) {
    std::vector<Eigen::Vector3d> world(points.size());
    double z_min = std::numeric_limits<double>::infinity();
    for (size_t i = 0; i < points.size(); ++i) {
      world[i] = rotation * points[i];
      z_min = std::min(z_min, world[i].z());
    }
    const Eigen::Vector3d com = rotation * center_of_mass;
    // OpenCV's hull takes float points; their 1e-5 mm rounding is far
    // below the contact tolerance.
    std::vector<cv::Point2f> contacts;
    for (const Eigen::Vector3d& w : world) {
      if (w.z() < z_min + contact_tolerance_mm) {
        contacts.emplace_back(static_cast<float>(w.x()),
                              static_cast<float>(w.y()));
      }
    }
    std::vector<cv::Point2f> hull_f;
    cv::convexHull(contacts, hull_f, /*clockwise=*/false);
    std::vector<cv::Point2d> hull(hull_f.begin(), hull_f.end());
    double twice_area = 0.0;  // shoelace; positive for counter-clockwise
    for (size_t i = 0; i < hull.size(); ++i) {
      twice_area += hull[i].cross(hull[(i + 1) % hull.size()]);
    }
    if (twice_area < 0) std::reverse(hull.begin(), hull.end());
    const cv::Point2d c(com.x(), com.y());

    // The tipping direction u (horizontal, unit) and a point p of the pivot.
    Eigen::Vector3d u, p;
    if (hull.size() == 1 || (hull.size() == 2 && cv::norm(hull[0] - hull[1]) <
                                                     contact_tolerance_mm)) {
      p = Eigen::Vector3d(hull[0].x, hull[0].y, z_min);
      u = Eigen::Vector3d(c.x - hull[0].x, c.y - hull[0].y, 0.0);
      if (u.norm() < 1e-9) return rotation;  // balanced on a point
      u.normalize();
    } else {
      if (hull.size() >= 3 &&
          cv::pointPolygonTest(hull_f, cv::Point2f(c), false) > 0) {
        // The support polygon holds the centre of mass. Level flat
        // contacts: turn their least-squares plane's normal onto +z.
        std::vector<Eigen::Vector3d> support;
        Eigen::Vector3d mean = Eigen::Vector3d::Zero();
        for (const Eigen::Vector3d& w : world) {
          if (w.z() < z_min + contact_tolerance_mm) {
            support.push_back(w);
            mean += w;
          }
        }
        mean /= static_cast<double>(support.size());
        Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
        for (const Eigen::Vector3d& w : support) {
          scatter += (w - mean) * (w - mean).transpose();
        }
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(scatter);
        Eigen::Vector3d normal = solver.eigenvectors().col(0);
        if (normal.z() < 0) normal = -normal;
        // Only a flat support (a face of a box, not a scan's curved base,
        // whose contacts would change when tilted) is levelled.
        double residual = 0.0;
        for (const Eigen::Vector3d& w : support) {
          residual = std::max(residual, std::abs(normal.dot(w - mean)));
        }
        if (residual > 0.01) return rotation;
        return Eigen::Quaterniond::FromTwoVectors(normal, up)
                   .toRotationMatrix() *
               rotation;
      }
      // The hull edge with the centre of mass farthest on its outer side.
      // For a segment (two contacts), both orientations are edges.
      double best = -std::numeric_limits<double>::infinity();
      const size_t n = hull.size();
      for (size_t i = 0; i < n; ++i) {
        const cv::Point2d a = hull[i], b = hull[(i + 1) % n];
        const cv::Point2d e = b - a;
        const double length = cv::norm(e);
        if (length < 1e-12) continue;
        // Counter-clockwise hull: the outward normal is (e.y, -e.x).
        cv::Point2d outward(e.y / length, -e.x / length);
        double distance = outward.dot(c - a);
        if (n == 2 && distance < 0) {
          outward = -outward;
          distance = -distance;
        }
        if (distance > best) {
          best = distance;
          u = Eigen::Vector3d(outward.x, outward.y, 0.0);
          p = Eigen::Vector3d(a.x, a.y, z_min);
        }
      }
      if (best <= 0) return rotation;  // on the boundary: balanced
    }
    // Rotation about a = up x u by theta maps u to cos u - sin up, so a
    // point at height z_r above the pivot and h along u reaches the plane
    // at theta = atan2(z_r, h), for h > 0.
    const Eigen::Vector3d axis = up.cross(u);
    double theta = std::numeric_limits<double>::infinity();
    for (const Eigen::Vector3d& w : world) {
      const Eigen::Vector3d r = w - p;
      const double h = r.dot(u);
      if (h <= 1e-6) continue;
      const double angle = std::atan2(std::max(r.z(), 0.0), h);
      if (angle > 1e-9) theta = std::min(theta, angle);
    }
    if (!std::isfinite(theta)) return rotation;
    rotation = Eigen::AngleAxisd(theta, axis).toRotationMatrix() * rotation;
  }
  return rotation;
}

}  // namespace posesynth
