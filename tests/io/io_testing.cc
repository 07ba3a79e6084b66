#include "io_testing.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "posesynth/core/error.h"

namespace posesynth {
namespace io_testing {

TempDir::TempDir(const std::string& name) {
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() /
      ("posesynth_" + name + "_" + std::to_string(getpid()));
  std::filesystem::remove_all(path);
  std::filesystem::create_directories(path);
  path_ = path.string();
}

TempDir::~TempDir() {
  std::error_code error;
  std::filesystem::remove_all(path_, error);
}

void WriteFile(const std::string& path, const std::string& content) {
  std::filesystem::create_directories(
      std::filesystem::path(path).parent_path());
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  file << content;
  ASSERT_TRUE(file.good()) << path;
}

void ExpectErrorContains(const std::function<void()>& call,
                         const std::vector<std::string>& parts) {
  try {
    call();
  } catch (const Error& e) {
    const std::string message = e.what();
    // Each message in the test's XML report (--gtest_output=xml), as
    // error_message_1, _2, ...: docs/bad_inputs.md quotes them.
    static std::string test;
    static int count = 0;
    const ::testing::TestInfo* info =
        ::testing::UnitTest::GetInstance()->current_test_info();
    const std::string name =
        info ? std::string(info->test_suite_name()) + "." + info->name() : "";
    if (name != test) {
      test = name;
      count = 0;
    }
    ::testing::Test::RecordProperty("error_message_" + std::to_string(++count),
                                    message);
    for (const std::string& part : parts) {
      EXPECT_NE(message.find(part), std::string::npos)
          << "message \"" << message << "\" lacks \"" << part << "\"";
    }
    return;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "threw a non-posesynth exception: " << e.what();
    return;
  }
  ADD_FAILURE() << "no posesynth::Error thrown; expected one containing \""
                << (parts.empty() ? std::string() : parts[0]) << "\"";
}

}  // namespace io_testing
}  // namespace posesynth
