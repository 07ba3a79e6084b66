#include "fuzz_input_file.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <vector>

namespace posesynth {
namespace {

void RemoveFuzzDirectory() {
  std::error_code ignored;
  std::filesystem::remove_all(FuzzDirectory(), ignored);
}

std::string MakeFuzzDirectory() {
  const char* tmpdir = std::getenv("TMPDIR");
  std::string pattern = std::string(tmpdir && *tmpdir ? tmpdir : "/tmp") +
                        "/posesynth_fuzz_XXXXXX";
  std::vector<char> buffer(pattern.begin(), pattern.end());
  buffer.push_back('\0');
  if (mkdtemp(buffer.data()) == nullptr) {
    std::perror("posesynth fuzz: mkdtemp");
    std::abort();
  }
  return std::string(buffer.data());
}

}  // namespace

const std::string& FuzzDirectory() {
  // Never destroyed, so that it outlives the exit handler that removes it.
  static const std::string* const directory = [] {
    const std::string* made = new std::string(MakeFuzzDirectory());
    std::atexit(RemoveFuzzDirectory);
    return made;
  }();
  return *directory;
}

std::string WriteFuzzInput(const std::string& relative_path,
                           const uint8_t* data, size_t size) {
  const std::filesystem::path path =
      std::filesystem::path(FuzzDirectory()) / relative_path;
  std::filesystem::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data),
            static_cast<std::streamsize>(size));
  out.close();
  if (!out) {
    std::fprintf(stderr, "posesynth fuzz: cannot write %s\n", path.c_str());
    std::abort();
  }
  return path.string();
}

}  // namespace posesynth
