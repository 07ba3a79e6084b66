#include "posesynth/core/progress_bar.h"

#include <gtest/gtest.h>

#include <cctype>
#include <chrono>
#include <string>
#include <thread>

namespace posesynth {
namespace {

// Waits past the bar's redraw interval (0.2 s), so the next Advance draws.
void WaitForRedraw() {
  std::this_thread::sleep_for(std::chrono::milliseconds(250));
}

TEST(ProgressBarTest, EstimatesTimeLeftOnlyAfterOnePercent) {
  ::testing::internal::CaptureStderr();
  {
    ProgressBar bar(1000, "testing", "px");
    WaitForRedraw();
    bar.Advance(5);  // 0.5%: no estimate yet
    WaitForRedraw();
    bar.Advance(495);  // 50%: an estimate, about the time so far
    bar.Advance(500);  // within the redraw interval: drawn at the end
  }
  const std::string output = ::testing::internal::GetCapturedStderr();
  const size_t early = output.find("5/1000");
  const size_t half = output.find("500/1000");
  const size_t end = output.find("1000/1000");
  ASSERT_NE(early, std::string::npos) << output;
  ASSERT_NE(half, std::string::npos) << output;
  ASSERT_NE(end, std::string::npos) << output;
  const std::string early_line = output.substr(early, half - early);
  const std::string half_line = output.substr(half, end - half);
  EXPECT_NE(early_line.find("ETA --"), std::string::npos) << early_line;
  EXPECT_EQ(half_line.find("ETA --"), std::string::npos) << half_line;
  const size_t eta = half_line.find("ETA ");
  ASSERT_NE(eta, std::string::npos) << half_line;
  EXPECT_TRUE(std::isdigit(static_cast<unsigned char>(half_line[eta + 4])))
      << half_line;
  EXPECT_NE(output.find("s  testing\n", end), std::string::npos) << output;
  EXPECT_NE(output.find("took", end), std::string::npos) << output;
}

}  // namespace
}  // namespace posesynth
