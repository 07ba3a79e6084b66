#pragma once

// The shared test data that tests/data_programs/make_test_data.cc writes:
// generated once per ctest run by a fixture's set-up test, only read by the
// tests.

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>

namespace posesynth {
namespace testing {

namespace shared_test_data_internal {

// The data directories this process generated, removed at its exit.
struct OwnedDirs {
  ~OwnedDirs() {
    for (const auto& [kind, dir] : dirs) std::filesystem::remove_all(dir);
  }
  std::map<std::string, std::string> dirs;
};

inline OwnedDirs& Owned() {
  static OwnedDirs owned;
  return owned;
}

}  // namespace shared_test_data_internal

// The directory of the data `kind`. Under ctest it is the fixture's,
// $POSESYNTH_TEST_FIXTURES_DIR/<kind> (tests/CMakeLists.txt sets the
// variable and makes the fixture's set-up run first). A test program run by
// hand generates the data itself, once per process, by running
// posesynth_make_test_data into <build>/<kind>_data_<pid>. Throws when the
// data cannot be had.
inline std::string SharedTestData(const std::string& kind) {
  if (const char* fixtures = std::getenv("POSESYNTH_TEST_FIXTURES_DIR")) {
    const std::string dir = std::string(fixtures) + "/" + kind;
    if (!std::filesystem::is_directory(dir)) {
      throw std::runtime_error("no test data " + dir +
                               ": did its fixture's set-up test fail?");
    }
    return dir;
  }
  auto& dirs = shared_test_data_internal::Owned().dirs;
  const auto found = dirs.find(kind);
  if (found != dirs.end()) return found->second;
  const std::string dir = std::string(POSESYNTH_BINARY_DIR) + "/" + kind +
                          "_data_" + std::to_string(getpid());
  const std::string command = std::string(POSESYNTH_MAKE_TEST_DATA) + " " +
                              kind + " " + dir + " >" + dir + ".log 2>&1";
  const int status = std::system(command.c_str());
  const bool made = status == 0 && std::filesystem::is_directory(dir);
  if (made) std::filesystem::remove(dir + ".log");
  if (!made) {
    throw std::runtime_error("posesynth_make_test_data " + kind +
                             " failed, see " + dir + ".log");
  }
  dirs[kind] = dir;
  return dir;
}

}  // namespace testing
}  // namespace posesynth
