#include "posesynth/io/flagfile.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "io_testing.h"

namespace posesynth {
namespace {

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
    SCOPED_TRACE(line);
    io_testing::ExpectErrorContains(
        [&] { ParseFlagfileLine(line, "a.flags:4: "); },
        {"a.flags:4: '", "' names no flag"});
  }
}

class ReadFlagfileTest : public ::testing::Test {
 protected:
  std::string Write(const std::string& name, const std::string& text) {
    const std::string path = dir_.path() + "/" + name;
    io_testing::WriteFile(path, text);
    return path;
  }
  io_testing::TempDir dir_{"flagfile_test"};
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
  const std::string missing = dir_.path() + "/missing.flags";
  io_testing::ExpectErrorContains([&] { ReadFlagfile(missing, all); },
                                  {"cannot read flagfile " + missing});

  const std::string bare = Write("bare.flags", "--a=1\n--flagfile\n");
  io_testing::ExpectErrorContains([&] { ReadFlagfile(bare, all); },
                                  {bare + ":2: --flagfile names no file"});

  const std::string nameless = Write("nameless.flags", "\n\n  --=1\n");
  io_testing::ExpectErrorContains([&] { ReadFlagfile(nameless, all); },
                                  {nameless + ":3: '--=1' names no flag"});

  const std::string first = dir_.path() + "/first.flags";
  const std::string second = Write("second.flags", "--flagfile=" + first);
  Write("first.flags", "--flagfile=" + second + "\n");
  io_testing::ExpectErrorContains([&] { ReadFlagfile(first, all); },
                                  {"flagfile " + first + " includes itself"});
}

}  // namespace
}  // namespace posesynth
