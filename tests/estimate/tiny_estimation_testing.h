#pragma once

// The data of the estimation programs' end-to-end tests: a tiny BOP dataset
// of one real LM-O model and a tiny forest trained on it, made once per
// ctest run by the set-up test TestData.tiny_estimation (tests/data_programs/
// make_test_data.cc) and only read by the tests.

#include <string>

namespace posesynth {
namespace testing {

// The object of the tiny data: LM-O 5, the can.
inline constexpr int kTinyEstimationObjId = 5;

// The directory of the tiny data: dir/dataset (a train split of 40 views of
// the can alone, a test split of 1 table scene x 2 images at 160x120) and
// dir/forest.bin (3 trees trained on the train split). Read only.
std::string TinyEstimationData();

// The annotated instances of obj_id in the test split of the BOP dataset at
// root, counted from its scene_gt.json.
int CountTestInstances(const std::string& root, int obj_id);

}  // namespace testing
}  // namespace posesynth
