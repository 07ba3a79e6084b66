// End-to-end: the example examples/estimate_with_bundle.cc with the shipped
// LM-O bundle (models/lmo) on a real LM-O colour frame given a depth from
// its ground truth (posesynth_stand_in_depth). It prints an estimate and its
// error for each of the frame's 8 objects, most of them correct; a bundle
// that is not one is named.

#include <gtest/gtest.h>

#include <filesystem>
#include <regex>
#include <string>

#include "../app_testing.h"

namespace posesynth {
namespace {

namespace fs = std::filesystem;
using testing::ReadText;

const std::string kExample =
    POSESYNTH_BINARY_DIR "/examples/estimate_with_bundle";

TEST(EstimateWithBundleExampleTest, FindsTheRealFramesObjects) {
  const std::string dir = testing::ProcessTestDir("estimate_with_bundle_test");
  fs::create_directories(dir);
  ASSERT_EQ(testing::RunProgram(
                POSESYNTH_BINARY_DIR "/posesynth_stand_in_depth",
                "--dataset=" POSESYNTH_SOURCE_DIR "/data/lmo --output_dir=" +
                    dir + "/real",
                dir + "/stand_in.log"),
            0)
      << ReadText(dir + "/stand_in.log");
  const std::string log = dir + "/log.txt";
  ASSERT_EQ(
      testing::RunProgram(
          kExample, POSESYNTH_SOURCE_DIR "/models/lmo " + dir + "/real", log),
      0)
      << ReadText(log);
  const std::string text = ReadText(log);
  EXPECT_NE(text.find("energy brachmann, 8 objects"), std::string::npos);
  // "object N: t = ..., ADD e mm (p% of the diameter)"
  const std::regex line(
      R"(object (\d+): t = \S+ \S+ \S+ mm, ADD(-S)? \S+ mm \((\S+)% of)");
  int objects = 0, correct = 0;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), line);
       it != std::sregex_iterator(); ++it) {
    ++objects;
    correct += std::stod((*it)[3]) < 10.0;
  }
  EXPECT_EQ(objects, 8) << text;
  // The shipped bundle finds 21 of the 24 objects of the 3 bundled frames
  // (scripts/demo.sh's step 7); 4 of 8 is the demo's bar for a frame.
  EXPECT_GE(correct, 4) << text;
  fs::remove_all(dir);
}

TEST(EstimateWithBundleExampleTest, NamesAFolderThatIsNoBundle) {
  const std::string dir = testing::ProcessTestDir("estimate_with_bundle_bad");
  fs::create_directories(dir);
  EXPECT_EQ(testing::RunProgram(kExample,
                                dir + " " + POSESYNTH_SOURCE_DIR "/data/lmo",
                                dir + "/log.txt"),
            1);
  EXPECT_NE(ReadText(dir + "/log.txt").find("is not a model bundle"),
            std::string::npos);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace posesynth
