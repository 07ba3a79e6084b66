#pragma once

#include <functional>
#include <string>
#include <vector>

namespace posesynth {
namespace io_testing {

// A fresh directory under the system's temporary directory, removed with
// everything in it on destruction.
class TempDir {
 public:
  explicit TempDir(const std::string& name);
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

void WriteFile(const std::string& path, const std::string& content);

// Expects `call` to throw posesynth::Error whose message contains every one of
// `parts`, and records the message as a property of the test
// (error_message_<n>, in the XML report).
void ExpectErrorContains(const std::function<void()>& call,
                         const std::vector<std::string>& parts);

}  // namespace io_testing
}  // namespace posesynth
