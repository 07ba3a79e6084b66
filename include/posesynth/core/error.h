#pragma once

#include <stdexcept>
#include <string>

namespace posesynth {

// The one exception type of posesynth. Its message names the file or value at
// fault and what is wrong with it ("scene_gt.json: key 'cam_R_m2c' missing").
// Apps catch it in main() and print it; nothing in the library aborts on bad
// input.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace posesynth
