#include "posesynth/core/atomic_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "posesynth/core/error.h"

namespace posesynth {
namespace {

namespace fs = std::filesystem;

std::string Read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

std::string Dir(const std::string& name) {
  const std::string dir =
      std::string(POSESYNTH_BINARY_DIR) + "/atomic_file_test/" + name;
  fs::remove_all(dir);
  return dir;
}

TEST(WriteFileAtomicallyTest, WritesReplacesAndLeavesNoTemporary) {
  const std::string dir = Dir("write");
  const std::string path = dir + "/sub/file.bin";
  WriteFileAtomically(path, std::string("a\0b", 3));
  EXPECT_EQ(Read(path), std::string("a\0b", 3));
  // A leftover of a killed writer does not matter.
  std::ofstream(path + ".partial") << "half";
  WriteFileAtomically(path, "second");
  EXPECT_EQ(Read(path), "second");
  EXPECT_FALSE(fs::exists(path + ".partial"));
}

TEST(WriteFileAtomicallyTest, AFailedWriteNamesTheFileAndKeepsTheOldOne) {
  const std::string dir = Dir("fail");
  const std::string path = dir + "/file.txt";
  WriteFileAtomically(path, "old");
  // The temporary cannot be created where a directory of its name stands.
  fs::create_directories(path + ".partial");
  try {
    WriteFileAtomically(path, "new");
    FAIL() << "the write must fail";
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find(path), std::string::npos);
  }
  EXPECT_EQ(Read(path), "old");
  // A parent that is a file cannot be created.
  EXPECT_THROW(WriteFileAtomically(path + "/inside.txt", "x"), Error);
}

}  // namespace
}  // namespace posesynth
