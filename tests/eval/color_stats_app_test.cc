// End-to-end: the posesynth_color_stats program on the bundled LM-O frames.
// Its table has a row for the background and one per object the frames
// show, whose pixels add up to the frames' pixels; each bad input ends it
// with exit code 1, a message naming the flag or file and the problem, and
// no table written.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "../app_testing.h"
#include "lmo_perturbed_results.h"

namespace posesynth {
namespace {

namespace fs = std::filesystem;

const std::string kApp = POSESYNTH_BINARY_DIR "/posesynth_color_stats";
constexpr int64_t kLmoFramePixels = 640 * 480;

using testing::ReadText;

int RunApp(const std::string& arguments, const std::string& log) {
  return testing::RunProgram(kApp, arguments, log);
}

// The rows of the table posesynth_color_stats writes, by column.
struct ColorTableRow {
  int obj_id = -1;
  int64_t pixels = 0;
  std::vector<double> values;  // mean_r .. pair_difference
};

std::vector<ColorTableRow> ReadColorTable(const std::string& path) {
  std::ifstream file(path);
  std::string header;
  std::getline(file, header);
  EXPECT_EQ(header,
            "obj_id,pixels,mean_r,mean_g,mean_b,std_r,std_g,std_b,saturation,"
            "value,pair_difference");
  std::vector<ColorTableRow> rows;
  for (std::string line; std::getline(file, line);) {
    std::stringstream fields(line);
    std::string field;
    ColorTableRow row;
    std::getline(fields, field, ',');
    row.obj_id = std::stoi(field);
    std::getline(fields, field, ',');
    row.pixels = std::stoll(field);
    while (std::getline(fields, field, ',')) {
      row.values.push_back(std::stod(field));
    }
    EXPECT_EQ(row.values.size(), 9u) << line;
    rows.push_back(row);
  }
  return rows;
}

class ColorStatsAppTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ =
        (fs::path(::testing::TempDir()) /
         ("color_stats_app_" +
          std::string(
              ::testing::UnitTest::GetInstance()->current_test_info()->name())))
            .string();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string dir_;
};

// With --min_visible_pixels=0 every instance counts, and each pixel of a
// frame is the background's or the one front-most instance's: the rows'
// pixels add up to the frame's.
TEST_F(ColorStatsAppTest, RowsCoverEveryPixelOfTheFrame) {
  const std::string output = dir_ + "/colors.csv";
  const std::string log = dir_ + "/log.txt";
  ASSERT_EQ(RunApp("--dataset=" + kLmoRoot +
                       " --split=test --max_images=1 --min_visible_pixels=0 "
                       "--output=" +
                       output,
                   log),
            0)
      << ReadText(log);
  const std::vector<ColorTableRow> rows = ReadColorTable(output);
  std::vector<int> obj_ids;
  int64_t pixels = 0;
  for (const ColorTableRow& row : rows) {
    obj_ids.push_back(row.obj_id);
    pixels += row.pixels;
    EXPECT_GT(row.pixels, 0) << "object " << row.obj_id;
    for (int channel = 0; channel < 3; ++channel) {
      EXPECT_GE(row.values[channel], 0.0) << "object " << row.obj_id;
      EXPECT_LE(row.values[channel], 255.0) << "object " << row.obj_id;
    }
  }
  // Row 0 is the background; the frame shows the 8 LM-O objects.
  EXPECT_EQ(obj_ids, (std::vector<int>{0, 1, 5, 6, 8, 9, 10, 11, 12}));
  EXPECT_EQ(pixels, kLmoFramePixels);
}

TEST_F(ColorStatsAppTest, ObjectsFlagKeepsTheBackgroundAndTheChosenObjects) {
  const std::string output = dir_ + "/colors.csv";
  const std::string log = dir_ + "/log.txt";
  ASSERT_EQ(RunApp("--dataset=" + kLmoRoot +
                       " --max_images=1 --objects=5,1 --output=" + output,
                   log),
            0)
      << ReadText(log);
  std::vector<int> obj_ids;
  for (const ColorTableRow& row : ReadColorTable(output)) {
    obj_ids.push_back(row.obj_id);
  }
  EXPECT_EQ(obj_ids, (std::vector<int>{0, 1, 5}));
}

TEST_F(ColorStatsAppTest, BadInputsAreNamedAndExitWithOne) {
  // A models root with models_info.json but no meshes.
  fs::create_directories(dir_ + "/models_only/models");
  fs::copy_file(kLmoRoot + "/models/models_info.json",
                dir_ + "/models_only/models/models_info.json");
  // A dataset whose test split holds no scene.
  fs::create_directories(dir_ + "/empty/test");
  // A file where the table's directory would be.
  std::ofstream(dir_ + "/a_file") << "not a directory\n";
  struct BadInput {
    std::string name, arguments, message;
  };
  const std::string lmo = " --dataset=" + kLmoRoot + " --max_images=1";
  const std::vector<BadInput> inputs = {
      {"no_dataset", "", "posesynth_color_stats: --dataset is required"},
      {"missing_dataset", " --dataset=" + dir_ + "/no_such_dataset",
       "posesynth_color_stats: " + dir_ +
           "/no_such_dataset: BOP dataset root is not a directory"},
      {"missing_models_root", lmo + " --models=" + dir_ + "/no_such_models",
       "posesynth_color_stats: " + dir_ +
           "/no_such_models: BOP dataset root is not a directory"},
      {"object_id_not_an_integer", lmo + " --objects=1,a",
       "posesynth_color_stats: --objects: 'a' is not an integer id"},
      {"missing_split", lmo + " --split=train",
       "posesynth_color_stats: " + kLmoRoot +
           "/train: split directory missing"},
      {"empty_split", " --dataset=" + dir_ + "/empty",
       "posesynth_color_stats: " + dir_ +
           "/empty/test: split directory holds no scene"},
      {"models_root_without_meshes", lmo + " --models=" + dir_ + "/models_only",
       "posesynth_color_stats: " + dir_ +
           "/models_only/models/obj_000001.ply: mesh file missing"},
      {"output_under_a_file", lmo + " --output=" + dir_ + "/a_file/colors.csv",
       "posesynth_color_stats: " + dir_ +
           "/a_file/colors.csv: cannot create directory " + dir_ + "/a_file"},
  };
  int n = 0;
  for (const BadInput& input : inputs) {
    // The input's own --output, if any, comes after this one and wins.
    const std::string output = dir_ + "/" + input.name + ".csv";
    const std::string log = dir_ + "/" + input.name + ".txt";
    EXPECT_EQ(RunApp("--output=" + output + input.arguments, log), 1)
        << input.name << ": " << ReadText(log);
    testing::RecordLoggedError(log, "error_message_" + std::to_string(++n));
    EXPECT_NE(ReadText(log).find(input.message), std::string::npos)
        << input.name << ": " << ReadText(log);
    EXPECT_FALSE(fs::exists(output)) << input.name;
  }
}

}  // namespace
}  // namespace posesynth
