#include "posesynth/bundle/stage_runner.h"

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "posesynth/core/atomic_file.h"
#include "posesynth/core/error.h"

namespace posesynth {
namespace {

namespace fs = std::filesystem;

std::string RecordPath(const std::string& name, const std::string& dir) {
  return (fs::path(dir) / (name + ".json")).string();
}

StageRecord ReadRecord(const std::string& path) {
  std::ifstream in(path);
  nlohmann::json json;
  try {
    in >> json;
    StageRecord record;
    record.name = json.at("name").get<std::string>();
    record.command = json.at("command").get<std::string>();
    record.wall_s = json.at("wall_s").get<double>();
    record.peak_rss_mb = json.at("peak_rss_mb").get<double>();
    return record;
  } catch (const nlohmann::json::exception& error) {
    throw Error(path + ": unreadable stage record (" + error.what() +
                "): delete it to run the stage again");
  }
}

}  // namespace

std::string QuoteCommand(const std::vector<std::string>& argv) {
  std::string command;
  for (const std::string& word : argv) {
    if (!command.empty()) command += ' ';
    const bool plain = !word.empty() &&
                       word.find_first_not_of(
                           "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRS"
                           "TUVWXYZ0123456789-_=./,:+@%") == std::string::npos;
    if (plain) {
      command += word;
      continue;
    }
    command += '\'';
    for (char c : word)
      command += c == '\'' ? std::string("'\\''") : std::string(1, c);
    command += '\'';
  }
  return command;
}

void WriteStageRecord(const StageRecord& record,
                      const std::string& records_dir) {
  const nlohmann::json json = {{"name", record.name},
                               {"command", record.command},
                               {"wall_s", record.wall_s},
                               {"peak_rss_mb", record.peak_rss_mb}};
  WriteFileAtomically(RecordPath(record.name, records_dir),
                      json.dump(2) + "\n");
}

StageRecord ReadStageRecord(const std::string& name,
                            const std::string& records_dir) {
  return ReadRecord(RecordPath(name, records_dir));
}

bool StageDone(const std::string& name, const std::string& records_dir) {
  return fs::is_regular_file(RecordPath(name, records_dir));
}

StageRecord RunStage(const Stage& stage, const std::string& records_dir) {
  const std::string record_path = RecordPath(stage.name, records_dir);
  if (fs::is_regular_file(record_path)) return ReadRecord(record_path);
  if (stage.argv.empty())
    throw Error("stage " + stage.name + " has no command");
  const std::string command = QuoteCommand(stage.argv);

  std::vector<char*> args;
  for (const std::string& word : stage.argv) {
    args.push_back(const_cast<char*>(word.c_str()));
  }
  args.push_back(nullptr);
  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid < 0) {
    throw Error("stage " + stage.name + ": cannot start a process (" +
                std::strerror(errno) + ")");
  }
  if (pid == 0) {
    if (!stage.working_dir.empty() && chdir(stage.working_dir.c_str()) != 0) {
      std::fprintf(stderr, "cannot enter %s: %s\n", stage.working_dir.c_str(),
                   std::strerror(errno));
      _exit(127);
    }
    execv(args[0], args.data());
    std::fprintf(stderr, "cannot run %s: %s\n", args[0], std::strerror(errno));
    _exit(127);
  }
  int status = 0;
  struct rusage usage {};
  pid_t waited;
  do {
    waited = wait4(pid, &status, 0, &usage);
  } while (waited < 0 && errno == EINTR);
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
          .count();
  if (waited != pid) {
    throw Error("stage " + stage.name + ": lost its process (" +
                std::strerror(errno) + ")");
  }
  if (WIFSIGNALED(status)) {
    throw Error("stage " + stage.name + " was killed by signal " +
                std::to_string(WTERMSIG(status)) + " (" +
                strsignal(WTERMSIG(status)) + "): " + command);
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    throw Error("stage " + stage.name + " failed with exit code " +
                std::to_string(WEXITSTATUS(status)) + ": " + command);
  }
  StageRecord record;
  record.name = stage.name;
  record.command = command;
  record.wall_s = wall_s;
  record.peak_rss_mb = usage.ru_maxrss / 1024.0;  // ru_maxrss is in KiB
  WriteStageRecord(record, records_dir);
  return record;
}

}  // namespace posesynth
