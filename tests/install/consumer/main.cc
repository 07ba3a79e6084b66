// Links the installed posesynth and checks a pose round trip through Kabsch.
#include <posesynth/core/kabsch.h>
#include <posesynth/core/se3.h>

#include <cstdio>

int main() {
  posesynth::Vector6d xi;
  xi << 0.1, -0.2, 0.3, 10.0, 20.0, 700.0;
  const posesynth::Pose truth = posesynth::SE3Exp(xi);
  const std::vector<Eigen::Vector3d> object = {
      {0, 0, 0}, {50, 0, 0}, {0, 40, 10}};
  std::vector<Eigen::Vector3d> camera;
  for (const auto& p : object) camera.push_back(truth * p);
  const auto estimate = posesynth::Kabsch(object, camera);
  if (!estimate ||
      (estimate->translation_mm() - truth.translation_mm()).norm() > 1e-6) {
    std::printf("consumer: wrong pose\n");
    return 1;
  }
  std::printf("consumer: ok\n");
  return 0;
}
