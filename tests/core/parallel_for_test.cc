#include "posesynth/core/parallel_for.h"

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <vector>

namespace posesynth {
namespace {

TEST(ParallelForTest, EveryItemOnceWithOneWorkerPerThread) {
  std::vector<std::atomic<int>> seen(1000);
  std::atomic<int> workers(0);
  ParallelFor(1000, 3, [&]() {
    ++workers;
    return [&](int64_t item) { ++seen[item]; };
  });
  EXPECT_EQ(workers.load(), 3);
  for (const std::atomic<int>& count : seen) EXPECT_EQ(count.load(), 1);
  // No item, and threads below one.
  ParallelFor(0, 2, [&]() { return [&](int64_t) { FAIL(); }; });
  std::atomic<int> items(0);
  ParallelFor(5, 0, [&]() { return [&](int64_t) { ++items; }; });
  EXPECT_EQ(items.load(), 5);
}

TEST(ParallelForTest, TheFirstErrorStopsTheOthersAndIsRethrown) {
  // On one thread exactly the items before the failing one ran.
  std::atomic<int> done(0);
  const auto fail_at_10 = [&]() {
    return [&](int64_t item) {
      if (item == 10) throw std::runtime_error("item 10 failed");
      ++done;
    };
  };
  try {
    ParallelFor(1000, 1, fail_at_10);
    FAIL() << "the error must reach the caller";
  } catch (const std::runtime_error& error) {
    EXPECT_STREQ(error.what(), "item 10 failed");
  }
  EXPECT_EQ(done.load(), 10);
  // On several, the error reaches the caller whichever thread met it.
  EXPECT_THROW(ParallelFor(1000, 3, fail_at_10), std::runtime_error);
  // An error while making a worker counts the same.
  EXPECT_THROW(ParallelFor(10, 2,
                           []() -> ItemWorker {
                             throw std::runtime_error("no renderer");
                           }),
               std::runtime_error);
}

}  // namespace
}  // namespace posesynth
