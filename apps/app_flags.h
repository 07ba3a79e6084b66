#pragma once

#include <gflags/gflags.h>
#include <glog/logging.h>

#include <exception>
#include <string>
#include <utility>
#include <vector>

#include "posesynth/core/comma_list.h"
#include "posesynth/core/error.h"
#include "posesynth/io/flagfile.h"

namespace posesynth {

// Parses the command line as gflags::ParseCommandLineFlags does, with one
// difference: a --flagfile may hold flags of other posesynth programs.
// configs/paper.flags and configs/small.flags keep the settings of every
// program in one file per scale, so each program takes from them the flags it
// defines and skips the rest (and says how many). Flags given directly on the
// command line are checked as usual: a misspelt one is an error. Throws
// posesynth::Error naming a flagfile that cannot be read or is malformed
// (ReadFlagfile).
inline void ParseAppFlags(int* argc, char*** argv) {
  static std::vector<std::string> storage;
  int skipped = 0;
  std::vector<std::string> files;
  const auto is_known = [](const std::string& name) {
    gflags::CommandLineFlagInfo info;
    return gflags::GetCommandLineFlagInfo(name.c_str(), &info) ||
           (name.rfind("no", 0) == 0 &&
            gflags::GetCommandLineFlagInfo(name.substr(2).c_str(), &info));
  };
  storage.push_back((*argv)[0]);
  for (int i = 1; i < *argc; ++i) {
    const std::string arg = (*argv)[i];
    const std::string::size_type dashes = arg.find_first_not_of('-');
    if (dashes != std::string::npos && dashes > 0 &&
        arg.compare(dashes, 9, "flagfile=") == 0) {
      const FlagfileContents contents =
          ReadFlagfile(arg.substr(dashes + 9), is_known);
      for (const FlagSetting& flag : contents.flags) {
        storage.push_back(flag.line);
      }
      files.insert(files.end(), contents.files.begin(), contents.files.end());
      skipped += contents.skipped;
    } else {
      storage.push_back(arg);
    }
  }
  static std::vector<char*> pointers;
  for (std::string& s : storage) pointers.push_back(s.data());
  pointers.push_back(nullptr);
  int new_argc = static_cast<int>(storage.size());
  char** new_argv = pointers.data();
  gflags::ParseCommandLineFlags(&new_argc, &new_argv, true);
  if (skipped > 0) {
    std::string names;
    for (const std::string& file : files) names += " " + file;
    LOG(INFO) << "flags: " << skipped << " flags of other programs in" << names
              << " skipped";
  }
  *argc = new_argc;
  *argv = new_argv;
}

// The non-empty items of a comma-separated list ("a,,b" -> {"a", "b"}).
inline std::vector<std::string> SplitList(const std::string& text) {
  std::vector<std::string> items;
  for (std::string& item : SplitCommas(text)) {
    if (!item.empty()) items.push_back(std::move(item));
  }
  return items;
}

// A comma-separated list of integer ids ("1,5,6"; empty items skipped), as
// the --*obj_ids and --objects flags take them. Throws posesynth::Error
// naming the flag and the item that is not an integer ("5x" included).
inline std::vector<int> ParseIdList(const std::string& flag_name,
                                    const std::string& text) {
  std::vector<int> ids;
  for (const std::string& item : SplitList(text)) {
    size_t parsed = 0;
    int id = 0;
    try {
      id = std::stoi(item, &parsed);
    } catch (const std::exception&) {
      parsed = 0;
    }
    if (parsed != item.size()) {
      throw Error("--" + flag_name + ": '" + item + "' is not an integer id");
    }
    ids.push_back(id);
  }
  return ids;
}

// The main() of every program: starts glog, sets the usage line, parses the
// flags with ParseAppFlags and returns run()'s exit code. A posesynth::Error
// or any other exception, from the flags or from run(), ends the program
// with "<program>: <message>" logged as an error and exit code 1.
//
// glog logs to stderr only (FLAGS_logtostderr), not to its default files
// under /tmp: a program's messages belong with its output, which a shell, a
// test or a scheduler (Slurm's --error, GNU parallel's --results) already
// keeps, while a set of files per run would pile up unseen
// (FLAGS_alsologtostderr would write both). --logtostderr=false on the
// command line restores glog's files (--log_dir).
template <typename Run>
int RunApp(const char* program, const char* usage, int argc, char** argv,
           Run run) {
  FLAGS_logtostderr = true;
  google::InitGoogleLogging(argv[0]);
  gflags::SetUsageMessage(usage);
  try {
    ParseAppFlags(&argc, &argv);
    return run();
  } catch (const Error& error) {
    LOG(ERROR) << program << ": " << error.what();
  } catch (const std::exception& error) {
    LOG(ERROR) << program << ": unexpected error: " << error.what();
  } catch (...) {
    LOG(ERROR) << program << ": unexpected error of unknown type";
  }
  return 1;
}

}  // namespace posesynth
