#pragma once

#include <gflags/gflags.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include "flagfile.h"
#include "posesynth/core/error.h"

namespace posesynth {

// Parses the command line as gflags::ParseCommandLineFlags does, with one
// difference: a --flagfile may hold flags of other posesynth programs.
// configs/paper.flags and configs/small.flags keep the settings of every
// program in one file per scale, so each program takes from them the flags it
// defines and skips the rest (and says how many). Flags given directly on the
// command line are checked as usual: a misspelt one is an error.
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
      FlagfileContents contents;
      try {
        contents = ReadFlagfile(arg.substr(dashes + 9), is_known);
      } catch (const Error& error) {
        std::fprintf(stderr, "error: %s\n", error.what());
        std::exit(1);
      }
      storage.insert(storage.end(), contents.flags.begin(),
                     contents.flags.end());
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
    std::fprintf(stderr, "flags: %d flags of other programs in", skipped);
    for (const std::string& file : files)
      std::fprintf(stderr, " %s", file.c_str());
    std::fprintf(stderr, " skipped\n");
  }
  *argc = new_argc;
  *argv = new_argv;
}

// A comma-separated list of integer ids ("1,5,6"; empty items skipped), as
// the --*obj_ids and --objects flags take them. Throws posesynth::Error
// naming the flag and the item that is not an integer ("5x" included).
inline std::vector<int> ParseIdList(const std::string& flag_name,
                                    const std::string& text) {
  std::vector<int> ids;
  size_t begin = 0;
  while (begin <= text.size()) {
    size_t end = text.find(',', begin);
    if (end == std::string::npos) end = text.size();
    const std::string item = text.substr(begin, end - begin);
    begin = end + 1;
    if (item.empty()) continue;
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

// The main() of every program: sets the usage line, parses the flags with
// ParseAppFlags and returns run()'s exit code; a posesynth::Error or any
// other exception becomes "<program>: <message>" on stderr and exit code 1.
template <typename Run>
int RunApp(const char* program, const char* usage, int argc, char** argv,
           Run run) {
  gflags::SetUsageMessage(usage);
  ParseAppFlags(&argc, &argv);
  try {
    return run();
  } catch (const Error& error) {
    std::fprintf(stderr, "%s: %s\n", program, error.what());
    return 1;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "%s: unexpected error: %s\n", program, error.what());
    return 1;
  }
}

}  // namespace posesynth
