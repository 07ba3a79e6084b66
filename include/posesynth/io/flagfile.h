#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace posesynth {

// One setting of a flagfile: the line "--name=value", or "--name" alone,
// which sets "true" (as gflags takes a boolean).
struct FlagSetting {
  std::string name;
  std::string value;
  std::string line;  // as the file has it, the blanks around it dropped
};

// The setting a flagfile line makes, or none for a comment: a line whose
// first non-blank character is not '-'. Throws posesynth::Error starting
// with `where` (a "file:line: " prefix) for a line that names no flag
// ("--", "--=x").
std::optional<FlagSetting> ParseFlagfileLine(const std::string& line,
                                             const std::string& where);

// What a flagfile holds for one program.
struct FlagfileContents {
  std::vector<FlagSetting> flags;  // in file order, includes in their place
  std::vector<std::string> files;  // the flagfile and those it names
  int skipped = 0;                 // flags that is_known refused
};

// Reads a flagfile as the programs take it: each line as ParseFlagfileLine
// reads it, and "--flagfile=path" reads path in its place (relative to the
// working directory, as gflags takes it). A flag whose name is_known refuses
// is skipped and counted. Throws posesynth::Error naming the file (and line)
// for a flagfile that cannot be read, a line that names no flag, a
// --flagfile without a file, and a flagfile that includes itself, directly
// or through others.
FlagfileContents ReadFlagfile(
    const std::string& path,
    const std::function<bool(const std::string&)>& is_known);

}  // namespace posesynth
