#pragma once

#include <string>
#include <vector>

namespace posesynth {

// One entry of BOP's test_targets_bop19.json: estimate inst_count instances
// of obj_id in the image (scene_id, im_id).
struct BopTarget {
  int scene_id = 0;
  int im_id = 0;
  int obj_id = 0;
  int inst_count = 0;
};

// The file's targets in file order. Throws posesynth::Error naming the file
// and the entry for a file that is missing or not a JSON list, an entry
// without one of the four keys or with a non-integer or negative value, and
// a (scene_id, im_id, obj_id) listed twice.
std::vector<BopTarget> ReadBopTargets(const std::string& path);
void WriteBopTargets(const std::string& path,
                     const std::vector<BopTarget>& targets);

}  // namespace posesynth
