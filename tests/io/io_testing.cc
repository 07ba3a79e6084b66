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
