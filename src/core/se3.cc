#include "posesynth/core/se3.h"

#include <cmath>

namespace posesynth {
namespace {

constexpr double kSmallAngleRad = 1e-4;

}  // namespace

Eigen::Matrix3d SkewSymmetric(const Eigen::Vector3d& v) {
  Eigen::Matrix3d skew;
  skew << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return skew;
}

Eigen::Matrix3d SO3Exp(const Eigen::Vector3d& omega_rad) {
  const double theta = omega_rad.norm();
  const Eigen::Matrix3d skew = SkewSymmetric(omega_rad);
  // exp = I + A [w]x + B [w]x^2 with A = sin(t)/t, B = (1 - cos t)/t^2.
  double a, b;
  if (theta < kSmallAngleRad) {
    const double theta2 = theta * theta;
    a = 1.0 - theta2 / 6.0;
    b = 0.5 - theta2 / 24.0;
  } else {
    a = std::sin(theta) / theta;
    b = (1.0 - std::cos(theta)) / (theta * theta);
  }
  return Eigen::Matrix3d::Identity() + a * skew + b * skew * skew;
}

Eigen::Vector3d SO3Log(const Eigen::Matrix3d& rotation) {
  // R = cos(t) I + sin(t) [a]x + (1 - cos t) a a^T, so R - R^T = 2 sin(t) [a]x
  // and tr R = 1 + 2 cos t; atan2 keeps t accurate at both ends of [0, pi].
  const Eigen::Vector3d vee(rotation(2, 1) - rotation(1, 2),
                            rotation(0, 2) - rotation(2, 0),
                            rotation(1, 0) - rotation(0, 1));
  const double sine = 0.5 * vee.norm();
  const double cosine = 0.5 * (rotation.trace() - 1.0);
  const double theta = std::atan2(sine, cosine);
  if (theta < kSmallAngleRad) {
    // theta / (2 sin theta) = 1/2 + theta^2 / 12 + O(theta^4).
    return (0.5 + theta * theta / 12.0) * vee;
  }
  if (M_PI - theta > 1e-3) {
    return theta / (2.0 * sine) * vee;
  }
  // Near pi the skew part vanishes; the symmetric part gives the axis:
  // a a^T = ((R + R^T) / 2 - cos(t) I) / (1 - cos t). Take its largest
  // column, and the sign from the (small but reliable) skew part.
  const Eigen::Matrix3d outer = (0.5 * (rotation + rotation.transpose()) -
                                 cosine * Eigen::Matrix3d::Identity()) /
                                (1.0 - cosine);
  int best = 0;
  outer.diagonal().maxCoeff(&best);
  Eigen::Vector3d axis = outer.col(best).normalized();
  if (axis.dot(vee) < 0.0) axis = -axis;
  return theta * axis;
}

Pose SE3Exp(const Vector6d& xi) {
  const Eigen::Vector3d omega = xi.head<3>();
  const Eigen::Vector3d v = xi.tail<3>();
  const double theta = omega.norm();
  const Eigen::Matrix3d skew = SkewSymmetric(omega);
  double b, c;  // V = I + B [w]x + C [w]x^2
  if (theta < kSmallAngleRad) {
    const double theta2 = theta * theta;
    b = 0.5 - theta2 / 24.0;
    c = 1.0 / 6.0 - theta2 / 120.0;
  } else {
    b = (1.0 - std::cos(theta)) / (theta * theta);
    c = (theta - std::sin(theta)) / (theta * theta * theta);
  }
  const Eigen::Matrix3d V =
      Eigen::Matrix3d::Identity() + b * skew + c * skew * skew;
  return Pose(SO3Exp(omega), V * v);
}

Vector6d SE3Log(const Pose& pose) {
  const Eigen::Vector3d omega = SO3Log(pose.rotation());
  const double theta = omega.norm();
  const Eigen::Matrix3d skew = SkewSymmetric(omega);
  // V^-1 = I - [w]x / 2 + D [w]x^2,  D = (1 - theta sin / (2 (1 - cos))) /
  // theta^2.
  double d;
  if (theta < kSmallAngleRad) {
    d = 1.0 / 12.0 + theta * theta / 720.0;
  } else {
    d = (1.0 - theta * std::sin(theta) / (2.0 * (1.0 - std::cos(theta)))) /
        (theta * theta);
  }
  const Eigen::Matrix3d V_inverse =
      Eigen::Matrix3d::Identity() - 0.5 * skew + d * skew * skew;
  Vector6d xi;
  xi.head<3>() = omega;
  xi.tail<3>() = V_inverse * pose.translation_mm();
  return xi;
}

Pose InterpolatePose(const Pose& from, const Pose& to, double t) {
  const Eigen::Vector3d omega =
      SO3Log(from.rotation().transpose() * to.rotation());
  return Pose(from.rotation() * SO3Exp(t * omega),
              (1.0 - t) * from.translation_mm() + t * to.translation_mm());
}

}  // namespace posesynth
