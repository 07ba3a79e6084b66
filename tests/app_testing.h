#pragma once

// Helpers of the tests that run a posesynth program end to end.

#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

namespace posesynth {
namespace testing {

// The whole text of a file ("" when it cannot be read).
inline std::string ReadText(const std::string& path) {
  std::ifstream file(path);
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

// Runs the program with the arguments, stdout and stderr to the file log;
// its exit code, or -1 when it did not exit normally.
inline int RunProgram(const std::string& program, const std::string& arguments,
                      const std::string& log) {
  const int status =
      std::system((program + " " + arguments + " >" + log + " 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace testing
}  // namespace posesynth
