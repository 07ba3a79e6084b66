#include "posesynth/io/flagfile.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "posesynth/core/error.h"

namespace posesynth {
namespace {

namespace fs = std::filesystem;

std::string MessageOf(const std::function<void()>& read) {
  try {
    read();
  } catch (const Error& error) {
    return error.what();
  }
  return "";
}

TEST(ParseFlagfileLineTest, ReadsNameValueAndTheLineWithoutBlanks) {
  const std::optional<FlagSetting> setting =
      ParseFlagfileLine("  --num_hypotheses=210 \r", "f:1: ");
  ASSERT_TRUE(setting.has_value());
  EXPECT_EQ(setting->name, "num_hypotheses");
  EXPECT_EQ(setting->value, "210");
  EXPECT_EQ(setting->line, "--num_hypotheses=210");
  // A value keeps its own '=' and blanks inside it.
  EXPECT_EQ(ParseFlagfileLine("-a=b=c d", "")->value, "b=c d");
}

TEST(ParseFlagfileLineTest, AFlagAloneIsTrue) {
  const std::optional<FlagSetting> setting =
      ParseFlagfileLine("--cnn_depth_pairs_move_pose", "");
  ASSERT_TRUE(setting.has_value());
  EXPECT_EQ(setting->name, "cnn_depth_pairs_move_pose");
  EXPECT_EQ(setting->value, "true");
}

TEST(ParseFlagfileLineTest, CommentsAndBlankLinesSetNothing) {
  EXPECT_FALSE(ParseFlagfileLine("# --num_hypotheses=3", "").has_value());
  EXPECT_FALSE(ParseFlagfileLine("   ", "").has_value());
  EXPECT_FALSE(ParseFlagfileLine("", "").has_value());
  EXPECT_FALSE(ParseFlagfileLine("num_hypotheses=3", "").has_value());
}

TEST(ParseFlagfileLineTest, ALineThatNamesNoFlagIsNamedWithWhere) {
  for (const std::string line : {"--", "--=5", " -=x"}) {
    const std::string message =
        MessageOf([&] { ParseFlagfileLine(line, "a.flags:4: "); });
    EXPECT_EQ(message.rfind("a.flags:4: '", 0), 0u) << line << ": " << message;
    EXPECT_NE(message.find("names no flag"), std::string::npos) << message;
  }
}

class ReadFlagfileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("flagfile_test_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Write(const std::string& name, const std::string& text) {
    const std::string path = (dir_ / name).string();
    std::ofstream(path) << text;
    return path;
  }
  fs::path dir_;
};

TEST_F(ReadFlagfileTest, IncludesAreReadInPlaceAndUnknownFlagsCounted) {
  const std::string inner = Write("inner.flags", "--b=2\n--other=9\n");
  const std::string outer =
      Write("outer.flags", "# settings\n--a=1\n--flagfile=" + inner +
                               "\n--c\n--other_too=1\n");
  const FlagfileContents contents = ReadFlagfile(
      outer,
      [](const std::string& name) { return name.rfind("other", 0) != 0; });
  ASSERT_EQ(contents.flags.size(), 3u);
  EXPECT_EQ(contents.flags[0].line, "--a=1");
  EXPECT_EQ(contents.flags[1].name, "b");
  EXPECT_EQ(contents.flags[2].value, "true");
  EXPECT_EQ(contents.skipped, 2);
  EXPECT_EQ(contents.files, (std::vector<std::string>{outer, inner}));
}

TEST_F(ReadFlagfileTest, MalformedFilesAreNamed) {
  const auto all = [](const std::string&) { return true; };
  const std::string missing = (dir_ / "missing.flags").string();
  EXPECT_NE(MessageOf([&] { ReadFlagfile(missing, all); }).find(missing),
            std::string::npos);

  const std::string bare = Write("bare.flags", "--a=1\n--flagfile\n");
  EXPECT_EQ(MessageOf([&] { ReadFlagfile(bare, all); }),
            bare + ":2: --flagfile names no file");

  const std::string nameless = Write("nameless.flags", "\n\n  --=1\n");
  EXPECT_EQ(MessageOf([&] { ReadFlagfile(nameless, all); }),
            nameless + ":3: '--=1' names no flag");

  const std::string first = (dir_ / "first.flags").string();
  const std::string second = Write("second.flags", "--flagfile=" + first);
  Write("first.flags", "--flagfile=" + second + "\n");
  EXPECT_NE(
      MessageOf([&] { ReadFlagfile(first, all); }).find("includes itself"),
      std::string::npos);
}

}  // namespace
}  // namespace posesynth
