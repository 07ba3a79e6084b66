// The shipped flagfiles name only flags that some program defines: each
// program skips the flags of a flagfile it does not know as another
// program's, so a misspelt name in configs/ would be dropped silently and
// the setting it meant left at its default.

#include <gtest/gtest.h>

#include <filesystem>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include "../app_testing.h"
#include "posesynth/io/flagfile.h"

namespace posesynth {
namespace {

namespace fs = std::filesystem;

// The names of the flags that the program posesynth_<...> defines, as
// gflags' --helpxml lists them.
std::set<std::string> DefinedFlags(const std::string& program) {
  const std::string xml =
      (fs::path(::testing::TempDir()) / (program + ".xml")).string();
  const std::string err =
      (fs::path(::testing::TempDir()) / (program + ".err")).string();
  testing::RunProgram(std::string(POSESYNTH_BINARY_DIR) + "/" + program,
                      "--helpxml", xml, err);
  const std::string text = testing::ReadText(xml);
  EXPECT_NE(text.find("<program>" + program + "</program>"), std::string::npos)
      << program << " --helpxml listed no flags: " << testing::ReadText(err);
  std::set<std::string> names;
  const std::regex name("<name>([^<]+)</name>");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), name);
       it != std::sregex_iterator(); ++it) {
    names.insert((*it)[1]);
  }
  return names;
}

// The flagfiles a user is told to pass: configs/*.flags and the shipped
// bundle's bundle.flags, relative to the source directory.
std::vector<std::string> ShippedFlagfiles() {
  std::vector<std::string> files = {"models/lmo/bundle.flags"};
  for (const fs::directory_entry& entry :
       fs::directory_iterator(fs::path(POSESYNTH_SOURCE_DIR) / "configs")) {
    if (entry.path().extension() == ".flags") {
      files.push_back("configs/" + entry.path().filename().string());
    }
  }
  return files;
}

TEST(ConfigFlags, EveryShippedFlagIsAProgramsFlag) {
  std::set<std::string> defined;
  int programs = 0;
  for (const fs::directory_entry& entry :
       fs::directory_iterator(fs::path(POSESYNTH_SOURCE_DIR) / "apps")) {
    if (entry.path().extension() != ".cc") continue;  // apps/<program>.cc
    const std::set<std::string> names =
        DefinedFlags(entry.path().stem().string());
    defined.insert(names.begin(), names.end());
    ++programs;
  }
  ASSERT_GE(programs, 10);
  ASSERT_GT(defined.count("num_hypotheses"), 0u);

  // A flagfile includes others relative to the working directory, as the
  // programs are run from the source directory.
  const fs::path working_directory = fs::current_path();
  fs::current_path(POSESYNTH_SOURCE_DIR);
  const std::vector<std::string> files = ShippedFlagfiles();
  EXPECT_GE(files.size(), 5u);
  for (const std::string& file : files) {
    // ReadFlagfile asks about the name of every flag it reads.
    std::vector<std::string> names;
    ReadFlagfile(file, [&names](const std::string& name) {
      names.push_back(name);
      return true;
    });
    EXPECT_FALSE(names.empty()) << file;
    for (const std::string& name : names) {
      EXPECT_EQ(defined.count(name), 1u)
          << file << ": --" << name << " is no program's flag";
    }
  }
  fs::current_path(working_directory);
}

}  // namespace
}  // namespace posesynth
