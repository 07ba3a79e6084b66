#include "posesynth/core/comma_list.h"

namespace posesynth {

std::vector<std::string> SplitCommas(const std::string& text) {
  std::vector<std::string> items;
  size_t begin = 0;
  while (true) {
    const size_t end = text.find(',', begin);
    if (end == std::string::npos) {
      items.push_back(text.substr(begin));
      return items;
    }
    items.push_back(text.substr(begin, end - begin));
    begin = end + 1;
  }
}

}  // namespace posesynth
