#include "posesynth/eval/recall_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "posesynth/io/image_io.h"

namespace posesynth {
namespace {

const cv::Scalar kBlack(0, 0, 0);
const cv::Scalar kGrid(220, 220, 220);
const cv::Scalar kLine(190, 120, 40);

std::string Number(const char* format, double value) {
  char text[32];
  std::snprintf(text, sizeof(text), format, value);
  return text;
}

void Text(cv::Mat& canvas, const std::string& text, int x, int y,
          double scale) {
  int baseline = 0;
  const cv::Size size =
      cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, scale, 1, &baseline);
  cv::putText(canvas, text, cv::Point(x - size.width / 2, y + size.height / 2),
              cv::FONT_HERSHEY_SIMPLEX, scale, kBlack, 1, cv::LINE_AA);
}

// One panel in the rectangle [x0, x1] x [y0, y1].
void Panel(cv::Mat& canvas, int x0, int x1, int y0, int y1,
           const std::string& title, const std::vector<double>& thresholds,
           const std::vector<double>& recalls, const char* tick_format) {
  Text(canvas, title, (x0 + x1) / 2, y0 - 25, 0.5);
  for (int tenth = 0; tenth <= 10; ++tenth) {
    const int y = y1 - (y1 - y0) * tenth / 10;
    cv::line(canvas, {x0, y}, {x1, y}, kGrid, 1);
    if (tenth % 2 == 0)
      Text(canvas, Number("%.1f", tenth / 10.0), x0 - 20, y, 0.4);
  }
  cv::line(canvas, {x0, y1}, {x1, y1}, kBlack, 1);
  cv::line(canvas, {x0, y0}, {x0, y1}, kBlack, 1);
  const int n = static_cast<int>(recalls.size());
  std::vector<cv::Point> points;
  for (int i = 0; i < n; ++i) {
    const int x = n > 1 ? x0 + (x1 - x0) * i / (n - 1) : (x0 + x1) / 2;
    const int y = static_cast<int>(std::lround(y1 - (y1 - y0) * recalls[i]));
    points.emplace_back(x, y);
    Text(canvas, Number(tick_format, thresholds[i]), x, y1 + 15, 0.35);
  }
  for (size_t i = 1; i < points.size(); ++i) {
    cv::line(canvas, points[i - 1], points[i], kLine, 2, cv::LINE_AA);
  }
  for (const cv::Point& point : points) {
    cv::circle(canvas, point, 3, kLine, cv::FILLED, cv::LINE_AA);
  }
}

}  // namespace

cv::Mat DrawRecallCurves(const Bop19Score& score) {
  const Bop19Recalls& all = score.all;
  cv::Mat canvas(420, 1200, CV_8UC3, cv::Scalar(255, 255, 255));
  Text(canvas,
       "BOP 2019 recall vs. threshold, " + std::to_string(all.num_targets) +
           " targets, AR " + Number("%.3f", all.ar),
       600, 20, 0.6);
  Panel(canvas, 60, 380, 80, 370,
        "VSD (mean over tau), AR " + Number("%.3f", all.vsd.average_recall),
        all.vsd_over_taus.thresholds, all.vsd_over_taus.recalls, "%.2f");
  Panel(canvas, 460, 780, 80, 370,
        "MSSD (x diameter), AR " + Number("%.3f", all.mssd.average_recall),
        all.mssd.thresholds, all.mssd.recalls, "%.2f");
  Panel(canvas, 860, 1180, 80, 370,
        "MSPD (px at 640), AR " + Number("%.3f", all.mspd.average_recall),
        all.mspd.thresholds, all.mspd.recalls, "%.0f");
  return canvas;
}

void WriteRecallPlot(const std::string& path, const Bop19Score& score) {
  WriteColorImage(path, DrawRecallCurves(score));
}

}  // namespace posesynth
