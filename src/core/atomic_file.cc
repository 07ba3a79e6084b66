#include "posesynth/core/atomic_file.h"

#include <filesystem>
#include <fstream>

#include "posesynth/core/error.h"

namespace posesynth {

void WriteFileAtomically(const std::string& path, const std::string& contents) {
  const std::filesystem::path parent =
      std::filesystem::path(path).parent_path();
  std::error_code error;
  if (!parent.empty()) std::filesystem::create_directories(parent, error);
  if (error) {
    throw Error(path + ": cannot create directory " + parent.string() + " (" +
                error.message() + ")");
  }
  const std::string temporary = path + ".partial";
  {
    std::ofstream file(temporary, std::ios::binary | std::ios::trunc);
    if (!file)
      throw Error(path + ": cannot write (cannot open " + temporary + ")");
    file.write(contents.data(), static_cast<std::streamsize>(contents.size()));
    file.close();
    if (!file) {
      std::filesystem::remove(temporary, error);
      throw Error(path + ": cannot write (writing " + temporary + " failed)");
    }
  }
  std::filesystem::rename(temporary, path, error);
  if (error) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw Error(path + ": cannot write (cannot rename " + temporary +
                " onto it: " + error.message() + ")");
  }
}

}  // namespace posesynth
