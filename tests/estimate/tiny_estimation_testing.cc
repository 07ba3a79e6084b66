#include "tiny_estimation_testing.h"

#include "../shared_test_data.h"
#include "posesynth/io/bop_dataset.h"

namespace posesynth {
namespace testing {

std::string TinyEstimationData() { return SharedTestData("tiny_estimation"); }

int CountTestInstances(const std::string& root, int obj_id) {
  const BopDataset dataset(root);
  int num_instances = 0;
  for (const int scene_id : dataset.SceneIds("test")) {
    for (const int im_id : dataset.ImageIds("test", scene_id)) {
      for (const auto& gt : dataset.LoadFrame("test", scene_id, im_id).gt) {
        num_instances += gt.obj_id == obj_id;
      }
    }
  }
  return num_instances;
}

}  // namespace testing
}  // namespace posesynth
