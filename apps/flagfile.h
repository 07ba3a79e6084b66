#pragma once

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "posesynth/core/error.h"

namespace posesynth {

// What a flagfile holds for one program.
struct FlagfileContents {
  std::vector<std::string> flags;  // "--name=value" lines, in file order
  std::vector<std::string> files;  // the flagfile and those it names
  int skipped = 0;                 // flags that is_known refused
};

namespace flagfile_internal {

inline void Expand(const std::string& path,
                   const std::function<bool(const std::string&)>& is_known,
                   std::vector<std::filesystem::path>* open_files,
                   FlagfileContents* contents) {
  std::error_code error;
  std::filesystem::path canonical =
      std::filesystem::weakly_canonical(path, error);
  if (error) canonical = path;
  for (const std::filesystem::path& open : *open_files) {
    if (open == canonical) {
      throw Error("flagfile " + path + " includes itself");
    }
  }
  std::ifstream in(path);
  if (!in) throw Error("cannot read flagfile " + path);
  open_files->push_back(canonical);
  contents->files.push_back(path);
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    const size_t begin = line.find_first_not_of(" \t");
    if (begin == std::string::npos || line[begin] != '-') continue;
    line = line.substr(begin, line.find_last_not_of(" \t\r") + 1 - begin);
    const size_t name_begin = line.find_first_not_of('-');
    const std::string name =
        name_begin == std::string::npos
            ? std::string()
            : line.substr(name_begin, line.find('=', name_begin) - name_begin);
    const std::string where = path + ":" + std::to_string(number) + ": ";
    if (name.empty()) throw Error(where + "'" + line + "' names no flag");
    if (name == "flagfile") {
      const size_t equals = line.find('=');
      if (equals == std::string::npos || equals + 1 == line.size()) {
        throw Error(where + "--flagfile names no file");
      }
      Expand(line.substr(equals + 1), is_known, open_files, contents);
    } else if (is_known(name)) {
      contents->flags.push_back(line);
    } else {
      ++contents->skipped;
    }
  }
  open_files->pop_back();
}

}  // namespace flagfile_internal

// Reads a flagfile as the programs take it: a line whose first non-blank
// character is '-' sets a flag ("--name=value", blanks around it dropped),
// any other line is a comment, and "--flagfile=path" reads path in its place
// (relative to the working directory, as gflags takes it). A flag whose name
// is_known refuses is skipped and counted. Throws posesynth::Error naming the
// file (and line) for a flagfile that cannot be read, a line that names no
// flag ("--"), a --flagfile without a file, and a flagfile that includes
// itself, directly or through others.
inline FlagfileContents ReadFlagfile(
    const std::string& path,
    const std::function<bool(const std::string&)>& is_known) {
  FlagfileContents contents;
  std::vector<std::filesystem::path> open_files;
  flagfile_internal::Expand(path, is_known, &open_files, &contents);
  return contents;
}

}  // namespace posesynth
