#include "posesynth/core/progress_bar.h"

#include <cstdio>

namespace posesynth {
namespace {

constexpr int kBarWidth = 24;
constexpr double kRedrawSeconds = 0.2;

}  // namespace

ProgressBar::ProgressBar(int64_t total, std::string label, std::string unit)
    : total_(total),
      label_(std::move(label)),
      unit_(std::move(unit)),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {}

ProgressBar::~ProgressBar() {
  std::lock_guard<std::mutex> lock(mutex_);
  Draw(true);
}

void ProgressBar::Advance(int64_t steps) {
  std::lock_guard<std::mutex> lock(mutex_);
  done_ += steps;
  const auto now = std::chrono::steady_clock::now();
  if (std::chrono::duration<double>(now - last_draw_).count() >=
      kRedrawSeconds) {
    last_draw_ = now;
    Draw(false);
  }
}

double ProgressBar::ElapsedSeconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() -
                                       start_)
      .count();
}

void ProgressBar::Draw(bool final_draw) {
  const double elapsed = ElapsedSeconds();
  const double fraction =
      total_ > 0 ? static_cast<double>(done_) / static_cast<double>(total_)
                 : 1.0;
  const int filled = static_cast<int>(fraction * kBarWidth + 0.5);
  const double rate = elapsed > 0.0 ? done_ / elapsed : 0.0;
  const double left = rate > 0.0 ? (total_ - done_) / rate : 0.0;
  std::string bar(kBarWidth, '.');
  for (int i = 0; i < filled && i < kBarWidth; ++i) bar[i] = '#';
  // Before 1% is done the rate says little (a forest's first leaf comes
  // only after the work of the levels above it), so no estimate yet.
  char time_text[32];
  if (final_draw) {
    std::snprintf(time_text, sizeof(time_text), "took %.0fs", elapsed);
  } else if (fraction < 0.01) {
    std::snprintf(time_text, sizeof(time_text), "ETA --");
  } else {
    std::snprintf(time_text, sizeof(time_text), "ETA %.0fs", left);
  }
  std::fprintf(stderr, "\r[%s] %lld/%lld  %.2f %s/s  %s  %s%s", bar.c_str(),
               static_cast<long long>(done_), static_cast<long long>(total_),
               rate, unit_.c_str(), time_text, label_.c_str(),
               final_draw ? "\n" : "");
  std::fflush(stderr);
}

}  // namespace posesynth
