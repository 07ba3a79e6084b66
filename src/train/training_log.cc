#include "posesynth/train/training_log.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "posesynth/cnn/energy_network.h"
#include "posesynth/core/atomic_file.h"
#include "posesynth/core/error.h"

namespace posesynth {
namespace {

constexpr int kWidth = 900;
constexpr int kPanelHeight = 300;
constexpr int kMargin = 60;

// Draws series (x = step) into one panel with its value range and labels.
void DrawPanel(cv::Mat& image, int top, const std::string& title,
               const std::vector<std::vector<cv::Point2d>>& series,
               const std::vector<cv::Scalar>& colors,
               const std::vector<std::string>& names, int num_steps) {
  double low = INFINITY, high = -INFINITY;
  for (const auto& points : series)
    for (const cv::Point2d& p : points) {
      low = std::min(low, p.y);
      high = std::max(high, p.y);
    }
  if (!std::isfinite(low)) low = 0.0, high = 1.0;
  if (high - low < 1e-9) high = low + 1.0;
  const cv::Rect area(kMargin, top + 30, kWidth - 2 * kMargin,
                      kPanelHeight - 60);
  cv::rectangle(image, area, cv::Scalar(0, 0, 0));
  cv::putText(image, title, {kMargin, top + 20}, cv::FONT_HERSHEY_SIMPLEX, 0.5,
              cv::Scalar(0, 0, 0));
  char label[64];
  std::snprintf(label, sizeof(label), "%.4g", high);
  cv::putText(image, label, {2, area.y + 10}, cv::FONT_HERSHEY_SIMPLEX, 0.35,
              cv::Scalar(0, 0, 0));
  std::snprintf(label, sizeof(label), "%.4g", low);
  cv::putText(image, label, {2, area.y + area.height}, cv::FONT_HERSHEY_SIMPLEX,
              0.35, cv::Scalar(0, 0, 0));
  std::snprintf(label, sizeof(label), "step %d", num_steps);
  cv::putText(image, label,
              {area.x + area.width - 60, area.y + area.height + 15},
              cv::FONT_HERSHEY_SIMPLEX, 0.35, cv::Scalar(0, 0, 0));
  auto to_pixel = [&](const cv::Point2d& p) {
    return cv::Point(
        area.x + static_cast<int>(p.x / std::max(1, num_steps) * area.width),
        area.y + static_cast<int>((high - p.y) / (high - low) * area.height));
  };
  for (size_t s = 0; s < series.size(); ++s) {
    for (size_t i = 1; i < series[s].size(); ++i) {
      cv::line(image, to_pixel(series[s][i - 1]), to_pixel(series[s][i]),
               colors[s], 1, cv::LINE_AA);
    }
    for (const cv::Point2d& p : series[s]) {
      cv::circle(image, to_pixel(p), 2, colors[s], cv::FILLED);
    }
    // Legends right-aligned, narrower when many, clear of the title.
    const int spacing = series.size() > 3 ? 60 : 100;
    cv::putText(
        image, names[s],
        {kWidth - kMargin - spacing * static_cast<int>(series.size() - s),
         top + 20},
        cv::FONT_HERSHEY_SIMPLEX, 0.45, colors[s]);
  }
}

// One colour per layer C1..F3.
const std::vector<cv::Scalar>& LayerColors() {
  static const std::vector<cv::Scalar> colors = {
      cv::Scalar(200, 0, 0),   cv::Scalar(0, 140, 0),   cv::Scalar(0, 0, 200),
      cv::Scalar(160, 0, 160), cv::Scalar(0, 140, 160), cv::Scalar(30, 30, 30),
      cv::Scalar(0, 110, 230)};
  return colors;
}

void PutLayerValues(std::ostream& out, const std::vector<double>& values,
                    size_t count) {
  for (size_t i = 0; i < count; ++i) {
    out << ',';
    if (i < values.size()) out << values[i];
  }
}

}  // namespace

void WriteTrainingLogCsv(const std::string& path,
                         const std::vector<TrainingLogRow>& log) {
  std::ostringstream out;
  const std::vector<std::string>& layers = EnergyNetwork::LayerNames();
  out << "step,energy_ground_truth,mean_sample_energy,min_sample_energy,"
         "acceptance_rate,learning_rate,validation_accuracy_percent,"
         "validation_instances";
  for (int i = 0; i < EnergyNetwork::kNumHiddenLayers; ++i) {
    out << ",saturated_" << layers[i];
  }
  for (const std::string& layer : layers) out << ",gradient_norm_" << layer;
  for (const std::string& layer : layers) out << ",step_norm_" << layer;
  out << ",search_truth_share,chain_start_rotation_deg,"
         "chain_start_translation_mm,chain_rotation_deg,chain_translation_mm,"
         "seconds\n";
  for (const TrainingLogRow& row : log) {
    out << row.step << ',' << row.energy_ground_truth << ','
        << row.mean_sample_energy << ',' << row.min_sample_energy << ','
        << row.acceptance_rate << ',' << row.learning_rate << ',';
    if (row.validation_accuracy >= 0.0) {
      out << row.validation_accuracy << ',' << row.validation_instances;
    } else {
      out << ',';
    }
    PutLayerValues(out, row.saturated_share, EnergyNetwork::kNumHiddenLayers);
    PutLayerValues(out, row.gradient_norm, EnergyNetwork::kNumLayers);
    PutLayerValues(out, row.step_norm, EnergyNetwork::kNumLayers);
    out << ',';
    if (row.search_truth_share >= 0.0) out << row.search_truth_share;
    for (double v :
         {row.chain_start_rotation_deg, row.chain_start_translation_mm,
          row.chain_rotation_deg, row.chain_translation_mm}) {
      out << ',';
      if (v >= 0.0) out << v;
    }
    out << ',' << row.seconds << '\n';
  }
  WriteFileAtomically(path, out.str());
}

void WriteTrainingLogPlot(const std::string& path,
                          const std::vector<TrainingLogRow>& log) {
  cv::Mat image(4 * kPanelHeight, kWidth, CV_8UC3, cv::Scalar(255, 255, 255));
  const std::vector<std::string>& layers = EnergyNetwork::LayerNames();
  std::vector<cv::Point2d> truth, samples, minimum, accuracy;
  std::vector<std::vector<cv::Point2d>> saturated(
      EnergyNetwork::kNumHiddenLayers),
      gradient(EnergyNetwork::kNumLayers);
  for (const TrainingLogRow& row : log) {
    const double x = row.step + 1;
    truth.emplace_back(x, row.energy_ground_truth);
    samples.emplace_back(x, row.mean_sample_energy);
    minimum.emplace_back(x, row.min_sample_energy);
    if (row.validation_accuracy >= 0.0) {
      accuracy.emplace_back(x, row.validation_accuracy);
    }
    for (size_t i = 0; i < row.saturated_share.size() && i < saturated.size();
         ++i) {
      saturated[i].emplace_back(x, row.saturated_share[i]);
    }
    for (size_t i = 0; i < row.gradient_norm.size() && i < gradient.size();
         ++i) {
      if (row.gradient_norm[i] > 0.0) {
        gradient[i].emplace_back(x, std::log10(row.gradient_norm[i]));
      }
    }
  }
  const int num_steps = log.empty() ? 1 : log.back().step + 1;
  DrawPanel(
      image, 0, "energy", {truth, samples, minimum},
      {cv::Scalar(0, 128, 0), cv::Scalar(0, 0, 200), cv::Scalar(200, 100, 0)},
      {"E(H_gt)", "mean E(H_k)", "min E(H_k)"}, num_steps);
  DrawPanel(image, kPanelHeight, "validation: percent correct", {accuracy},
            {cv::Scalar(200, 0, 0)}, {"accuracy %"}, num_steps);
  const std::vector<cv::Scalar>& colors = LayerColors();
  DrawPanel(
      image, 2 * kPanelHeight, "share of saturated tanh (|h| > 0.99)",
      saturated, std::vector<cv::Scalar>(colors.begin(), colors.begin() + 6),
      std::vector<std::string>(layers.begin(), layers.begin() + 6), num_steps);
  DrawPanel(image, 3 * kPanelHeight, "log10 gradient norm per layer", gradient,
            colors, layers, num_steps);
  std::vector<uint8_t> png;
  if (!cv::imencode(".png", image, png)) {
    throw Error(path + ": cannot encode the PNG");
  }
  WriteFileAtomically(path, std::string(png.begin(), png.end()));
}

}  // namespace posesynth
