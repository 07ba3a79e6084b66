#include "posesynth/render/rasterizer_threads.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <optional>
#include <string>

namespace posesynth {
namespace {

// Restores LP_NUM_THREADS as it was when the test began.
class RasterizerThreadsTest : public testing::Test {
 protected:
  void SetUp() override {
    if (const char* value = std::getenv("LP_NUM_THREADS")) saved_ = value;
  }
  void TearDown() override {
    if (saved_) {
      setenv("LP_NUM_THREADS", saved_->c_str(), 1);
    } else {
      unsetenv("LP_NUM_THREADS");
    }
  }

 private:
  std::optional<std::string> saved_;
};

TEST_F(RasterizerThreadsTest, AskForNoRasterizerThreadsWhenUnset) {
  unsetenv("LP_NUM_THREADS");
  RasterizeOnTheDrawingThread();
  ASSERT_NE(std::getenv("LP_NUM_THREADS"), nullptr);
  EXPECT_STREQ(std::getenv("LP_NUM_THREADS"), "0");
}

TEST_F(RasterizerThreadsTest, KeepTheUsersSetting) {
  setenv("LP_NUM_THREADS", "3", 1);
  RasterizeOnTheDrawingThread();
  EXPECT_STREQ(std::getenv("LP_NUM_THREADS"), "3");
}

}  // namespace
}  // namespace posesynth
