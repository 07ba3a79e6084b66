#include "posesynth/core/parallel_for.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace posesynth {

void ParallelFor(int64_t count, int num_threads,
                 const std::function<ItemWorker()>& make_worker) {
  std::atomic<int64_t> next(0);
  std::exception_ptr first_error;
  std::mutex error_mutex;
  const auto run = [&]() {
    try {
      const ItemWorker work = make_worker();
      for (int64_t item = next++; item < count; item = next++) work(item);
    } catch (...) {
      std::lock_guard<std::mutex> lock(error_mutex);
      if (!first_error) first_error = std::current_exception();
      next = count;
    }
  };
  std::vector<std::thread> threads;
  for (int t = 1; t < std::max(1, num_threads); ++t) threads.emplace_back(run);
  run();  // the calling thread is one of them
  for (std::thread& thread : threads) thread.join();
  if (first_error) std::rethrow_exception(first_error);
}

}  // namespace posesynth
