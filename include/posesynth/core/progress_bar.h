#pragma once

#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>

namespace posesynth {

// A text progress bar on stderr for long work: done/total, rate per second
// and estimated time left, redrawn at most every 0.2 s (and at the end).
// Thread-safe: workers may call Advance() concurrently.
//   [#########...........]  45/100  3.2 img/s  ETA 17s  generating test split
class ProgressBar {
 public:
  ProgressBar(int64_t total, std::string label, std::string unit = "it");
  ~ProgressBar();  // draws the final state and a newline

  void Advance(int64_t steps = 1);
  double ElapsedSeconds() const;

 private:
  void Draw(bool final_draw);

  const int64_t total_;
  const std::string label_;
  const std::string unit_;
  int64_t done_ = 0;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
  std::mutex mutex_;
};

}  // namespace posesynth
