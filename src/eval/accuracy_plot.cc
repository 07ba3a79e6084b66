#include "posesynth/eval/accuracy_plot.h"

#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>

#include "posesynth/core/error.h"
#include "posesynth/io/image_io.h"

namespace posesynth {
namespace {

const cv::Scalar kBlack(0, 0, 0);
const cv::Scalar kGrid(220, 220, 220);
const cv::Scalar kBar(190, 120, 40);
const cv::Scalar kCountText(110, 110, 110);
const cv::Scalar kAllInstances(40, 40, 220);
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

// Text centred horizontally on x with its baseline at y.
void PutTextCentered(cv::Mat& canvas, const std::string& text, int x, int y,
                     double scale, const cv::Scalar& color, int thickness = 1) {
  int baseline = 0;
  const cv::Size size =
      cv::getTextSize(text, kFont, scale, thickness, &baseline);
  cv::putText(canvas, text, cv::Point(x - size.width / 2, y), kFont, scale,
              color, thickness, cv::LINE_AA);
}

// Text right-aligned to x, vertically centred on y.
void PutTextRight(cv::Mat& canvas, const std::string& text, int x, int y,
                  double scale, const cv::Scalar& color) {
  int baseline = 0;
  const cv::Size size = cv::getTextSize(text, kFont, scale, 1, &baseline);
  cv::putText(canvas, text, cv::Point(x - size.width, y + size.height / 2),
              kFont, scale, color, 1, cv::LINE_AA);
}

// Text turned by 90 degrees (reading upwards), centred on (x, y).
void PutTextVertical(cv::Mat& canvas, const std::string& text, int x, int y,
                     double scale, const cv::Scalar& color) {
  int baseline = 0;
  const cv::Size size = cv::getTextSize(text, kFont, scale, 1, &baseline);
  cv::Mat horizontal(size.height + baseline + 4, size.width + 4, CV_8UC3,
                     cv::Scalar(255, 255, 255));
  cv::putText(horizontal, text, cv::Point(2, size.height + 2), kFont, scale,
              color, 1, cv::LINE_AA);
  cv::Mat vertical;
  cv::rotate(horizontal, vertical, cv::ROTATE_90_COUNTERCLOCKWISE);
  const cv::Rect target(x - vertical.cols / 2, y - vertical.rows / 2,
                        vertical.cols, vertical.rows);
  const cv::Rect clipped = target & cv::Rect(0, 0, canvas.cols, canvas.rows);
  vertical(cv::Rect(clipped.x - target.x, clipped.y - target.y, clipped.width,
                    clipped.height))
      .copyTo(canvas(clipped));
}

std::string Format(const char* format, double value) {
  char text[64];
  std::snprintf(text, sizeof(text), format, value);
  return text;
}

}  // namespace

cv::Mat DrawAccuracyVersusOcclusion(const EvaluationSummary& summary,
                                    int width_px, int height_px) {
  if (width_px < 400 || height_px < 300) {
    throw Error(
        "DrawAccuracyVersusOcclusion: the plot must be at least "
        "400x300 px");
  }
  cv::Mat canvas(height_px, width_px, CV_8UC3, cv::Scalar(255, 255, 255));
  const int left = 80, right = width_px - 30, top = 60, bottom = height_px - 90;
  const auto y_of_percent = [&](double percent) {
    return static_cast<int>(
        std::lround(bottom - (bottom - top) * percent / 100.0));
  };

  // Title.
  const std::string title =
      "Correct poses vs. occlusion (ADD / ADD-S < " +
      Format("%.0f", 100.0 * summary.correct_fraction_of_diameter) +
      "% of diameter)";
  PutTextCentered(canvas, title, (left + right) / 2, 30, 0.6, kBlack, 1);

  // Horizontal grid and y ticks every 10%, labelled every 20%.
  for (int percent = 0; percent <= 100; percent += 10) {
    const int y = y_of_percent(percent);
    cv::line(canvas, cv::Point(left, y), cv::Point(right, y), kGrid, 1);
    cv::line(canvas, cv::Point(left - 5, y), cv::Point(left, y), kBlack, 1);
    if (percent % 20 == 0) {
      PutTextRight(canvas, std::to_string(percent), left - 8, y, 0.45, kBlack);
    }
  }

  // Bars.
  const double bin_width =
      (right - left) / static_cast<double>(kNumOcclusionBins);
  for (int bin = 0; bin < kNumOcclusionBins; ++bin) {
    const AccuracyCount& count = summary.by_occlusion[bin];
    const int x0 = static_cast<int>(std::lround(left + bin * bin_width));
    const int x_center =
        static_cast<int>(std::lround(left + (bin + 0.5) * bin_width));
    const int half_bar = static_cast<int>(0.35 * bin_width);
    const double percent = count.PercentCorrect();
    if (!std::isnan(percent)) {
      const int y = y_of_percent(percent);
      cv::rectangle(canvas, cv::Point(x_center - half_bar, y),
                    cv::Point(x_center + half_bar, bottom), kBar, cv::FILLED);
      cv::rectangle(canvas, cv::Point(x_center - half_bar, y),
                    cv::Point(x_center + half_bar, bottom), kBlack, 1);
      PutTextCentered(canvas, Format("%.1f", percent), x_center, y - 6, 0.45,
                      kBlack);
    }
    cv::line(canvas, cv::Point(x0, bottom), cv::Point(x0, bottom + 5), kBlack,
             1);
    PutTextCentered(
        canvas, std::to_string(bin * 10) + "-" + std::to_string(bin * 10 + 10),
        x_center, bottom + 20, 0.45, kBlack);
    PutTextCentered(canvas, "n=" + std::to_string(count.num_instances),
                    x_center, bottom + 40, 0.4, kCountText);
  }
  cv::line(canvas, cv::Point(right, bottom), cv::Point(right, bottom + 5),
           kBlack, 1);

  // The percentage over all instances, dashed.
  const double all_percent = summary.all_instances.PercentCorrect();
  if (!std::isnan(all_percent)) {
    const int y = y_of_percent(all_percent);
    for (int x = left; x < right; x += 12) {
      cv::line(canvas, cv::Point(x, y), cv::Point(std::min(x + 7, right), y),
               kAllInstances, 2);
    }
    cv::putText(canvas, "all: " + Format("%.1f%%", all_percent),
                cv::Point(right - 110, y - 6), kFont, 0.45, kAllInstances, 1,
                cv::LINE_AA);
  }

  // Axes and their labels.
  cv::line(canvas, cv::Point(left, top), cv::Point(left, bottom), kBlack, 1);
  cv::line(canvas, cv::Point(left, bottom), cv::Point(right, bottom), kBlack,
           1);
  PutTextCentered(canvas, "occlusion 1 - visib_fract (%)", (left + right) / 2,
                  height_px - 18, 0.55, kBlack);
  PutTextVertical(canvas, "correct poses (%)", 22, (top + bottom) / 2, 0.55,
                  kBlack);
  return canvas;
}

void WriteAccuracyVersusOcclusionPlot(const std::string& path,
                                      const EvaluationSummary& summary) {
  WriteColorImage(path, DrawAccuracyVersusOcclusion(summary));
}

}  // namespace posesynth
