#include "posesynth/train/prediction_memory.h"

#include <gtest/gtest.h>

#include "posesynth/core/error.h"

namespace posesynth {
namespace {

TEST(PredictionMemoryTest, PhysicalMemoryIsKnownOnLinux) {
  // Every machine that runs these tests has more than 256 MB.
  EXPECT_GT(PhysicalMemoryBytes(), 256e6);
}

TEST(PredictionMemoryTest, ThreeQuartersOfTheMemoryFitAndMoreIsRefused) {
  // 3 predictions of 1 GB are exactly 3/4 of 4 GB: they fit.
  EXPECT_NO_THROW(CheckPredictionsFit("d/test", 3, 1000000000,
                                      "cnn_train_max_images", 4e9));
  // A fourth is too many.
  try {
    CheckPredictionsFit("d/test", 4, 1000000000, "cnn_train_max_images", 4e9);
    FAIL() << "4 GB of predictions fit in 4 GB";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(),
                 "d/test: the forest predictions of 4 images would hold 4.0 "
                 "GB (1000 MB each), more than 3/4 of this machine's 4.0 GB: "
                 "use fewer images (--cnn_train_max_images)");
  }
}

TEST(PredictionMemoryTest, UnknownMemoryChecksNothing) {
  EXPECT_NO_THROW(CheckPredictionsFit("d/test", 1000, 1000000000,
                                      "cnn_train_max_images", 0.0));
}

}  // namespace
}  // namespace posesynth
