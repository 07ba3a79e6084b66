#pragma once

#include <string>
#include <vector>

namespace posesynth {

// The items of a comma-separated list in order, empty ones kept: "a,,b"
// gives {"a", "", "b"}, "" gives {""}. The caller decides what an empty item
// means: the apps' lists skip it (SplitList), several weights files refuse
// it (MakeEnergy).
std::vector<std::string> SplitCommas(const std::string& text);

}  // namespace posesynth
