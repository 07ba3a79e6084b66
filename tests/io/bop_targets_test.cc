// ReadBopTargets reads what WriteBopTargets writes and names each malformed
// entry with its file.

#include "posesynth/io/bop_targets.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "posesynth/core/error.h"

namespace posesynth {
namespace {

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          (name + "_" + std::to_string(getpid()) + ".json"))
      .string();
}

TEST(BopTargetsTest, RoundTrips) {
  const std::string path = TempPath("targets");
  WriteBopTargets(path, {{2, 8, 1, 1}, {2, 8, 5, 2}});
  const std::vector<BopTarget> targets = ReadBopTargets(path);
  std::filesystem::remove(path);
  ASSERT_EQ(targets.size(), 2u);
  EXPECT_EQ(targets[1].obj_id, 5);
  EXPECT_EQ(targets[1].inst_count, 2);
  EXPECT_EQ(targets[0].im_id, 8);
}

TEST(BopTargetsTest, MalformedEntriesAreNamed) {
  const struct {
    std::string text, expected;
  } cases[] = {
      {"{}", "expected a list of targets"},
      {"[{\"scene_id\": 2, \"im_id\": 8, \"obj_id\": 1}]",
       "target 0: key 'inst_count' missing"},
      {"[{\"scene_id\": 2, \"im_id\": 8, \"obj_id\": 1, \"inst_count\": -1}]",
       "'inst_count' is -1, expected a non-negative integer"},
      {"[{\"scene_id\": 2, \"im_id\": 8, \"obj_id\": 1, \"inst_count\": 1},"
       " {\"scene_id\": 2, \"im_id\": 8, \"obj_id\": 1, \"inst_count\": 1}]",
       "target 1: scene 2 image 8 object 1 is listed twice"},
      {"[", "not valid JSON"},
  };
  const std::string path = TempPath("bad_targets");
  for (const auto& c : cases) {
    std::ofstream(path) << c.text;
    try {
      ReadBopTargets(path);
      ADD_FAILURE() << c.text << " was accepted";
    } catch (const Error& error) {
      const std::string message = error.what();
      EXPECT_NE(message.find(path), std::string::npos) << message;
      EXPECT_NE(message.find(c.expected), std::string::npos) << message;
    }
  }
  std::filesystem::remove(path);
  EXPECT_THROW(ReadBopTargets(path), Error);
}

}  // namespace
}  // namespace posesynth
