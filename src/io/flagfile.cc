#include "posesynth/io/flagfile.h"

#include <filesystem>
#include <fstream>

#include "posesynth/core/error.h"

namespace posesynth {
namespace {

void Expand(const std::string& path,
            const std::function<bool(const std::string&)>& is_known,
            std::vector<std::filesystem::path>& open_files,
            FlagfileContents& contents) {
  std::error_code error;
  std::filesystem::path canonical =
      std::filesystem::weakly_canonical(path, error);
  if (error) canonical = path;
  for (const std::filesystem::path& open : open_files) {
    if (open == canonical) {
      throw Error("flagfile " + path + " includes itself");
    }
  }
  std::ifstream in(path);
  if (!in) throw Error("cannot read flagfile " + path);
  open_files.push_back(canonical);
  contents.files.push_back(path);
  std::string text;
  for (int number = 1; std::getline(in, text); ++number) {
    const std::string where = path + ":" + std::to_string(number) + ": ";
    std::optional<FlagSetting> setting = ParseFlagfileLine(text, where);
    if (!setting) continue;
    if (setting->name == "flagfile") {
      if (setting->line.find('=') == std::string::npos ||
          setting->value.empty()) {
        throw Error(where + "--flagfile names no file");
      }
      Expand(setting->value, is_known, open_files, contents);
    } else if (is_known(setting->name)) {
      contents.flags.push_back(std::move(*setting));
    } else {
      ++contents.skipped;
    }
  }
  open_files.pop_back();
}

}  // namespace

std::optional<FlagSetting> ParseFlagfileLine(const std::string& line,
                                             const std::string& where) {
  const size_t begin = line.find_first_not_of(" \t");
  if (begin == std::string::npos || line[begin] != '-') return std::nullopt;
  FlagSetting setting;
  setting.line = line.substr(begin, line.find_last_not_of(" \t\r") + 1 - begin);
  const size_t name_begin = setting.line.find_first_not_of('-');
  const size_t equals = setting.line.find('=');
  if (name_begin == std::string::npos || name_begin == equals) {
    throw Error(where + "'" + setting.line + "' names no flag");
  }
  setting.name = setting.line.substr(name_begin, equals - name_begin);
  setting.value =
      equals == std::string::npos ? "true" : setting.line.substr(equals + 1);
  return setting;
}

FlagfileContents ReadFlagfile(
    const std::string& path,
    const std::function<bool(const std::string&)>& is_known) {
  FlagfileContents contents;
  std::vector<std::filesystem::path> open_files;
  Expand(path, is_known, open_files, contents);
  return contents;
}

}  // namespace posesynth
