#pragma once

// Helpers of the tests that run a posesynth program end to end.

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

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

// Runs the program with the arguments, stdout to the file out and stderr to
// the file err; its exit code, or -1 when it did not exit normally.
inline int RunProgram(const std::string& program, const std::string& arguments,
                      const std::string& out, const std::string& err) {
  const int status = std::system(
      (program + " " + arguments + " >" + out + " 2>" + err).c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// Starts the program with the arguments in a child process, stdout and
// stderr to the file log (emptied before it returns, so that what the log
// shows is this run's), and returns at once: the child's pid (the
// program's own: the shell that redirects execs it).
inline pid_t StartProgram(const std::string& program,
                          const std::string& arguments,
                          const std::string& log) {
  std::ofstream(log, std::ios::trunc).close();
  const std::string command =
      "exec " + program + " " + arguments + " >" + log + " 2>&1";
  const pid_t pid = fork();
  if (pid == 0) {
    execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}

// Whether the program started by StartProgram still runs (false once it
// has exited; its exit status is then collected).
inline bool ProgramRuns(pid_t pid) {
  int status = 0;
  return waitpid(pid, &status, WNOHANG) == 0;
}

// Kills the program started by StartProgram with SIGKILL and waits for it:
// true when the signal ended it, false when it had exited before.
inline bool KillProgram(pid_t pid) {
  kill(pid, SIGKILL);
  int status = 0;
  if (waitpid(pid, &status, 0) != pid) return false;
  return WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL;
}

// Records the message of the last error the program logged in the file log
// (glog's "E... ] <message>" line) as the property `key` of the running
// test, in its XML report (--gtest_output=xml); docs/bad_inputs.md quotes
// them.
inline void RecordLoggedError(const std::string& log, const std::string& key) {
  std::stringstream text(ReadText(log));
  std::string message;
  for (std::string line; std::getline(text, line);) {
    const size_t end = line.find("] ");
    if (line.rfind("E", 0) == 0 && end != std::string::npos)
      message = line.substr(end + 2);
  }
  ::testing::Test::RecordProperty(key, message);
}

// An empty directory <build>/<name>_<pid> for a test suite's files: one per
// process, since ctest runs a suite's tests in parallel processes, each
// with its own set-up.
inline std::string ProcessTestDir(const std::string& name) {
  const std::string dir = std::string(POSESYNTH_BINARY_DIR) + "/" + name + "_" +
                          std::to_string(getpid());
  std::filesystem::remove_all(dir);
  return dir;
}

}  // namespace testing
}  // namespace posesynth
