#include "posesynth/estimate/energy_probe_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "posesynth/core/error.h"
#include "posesynth/core/quantile.h"
#include "posesynth/energy/channel_swap.h"

namespace posesynth {

PathShape DescribePath(const std::vector<double>& energies) {
  PathShape shape;
  if (energies.size() < 2) return shape;
  shape.descends = true;
  for (size_t i = 1; i < energies.size(); ++i) {
    if (energies[i] > energies[i - 1]) shape.descends = false;
  }
  const double ends = std::max(energies.front(), energies.back());
  for (size_t i = 1; i + 1 < energies.size(); ++i) {
    if (energies[i] > ends) shape.barrier = true;
  }
  return shape;
}

namespace {

void AddSearch(ProbeGroupRow::Search& row, const ProbedSearch& search,
               double truth_energy, double estimate_energy,
               std::vector<double>* ranks, std::vector<double>* rotations,
               std::vector<double>* translations) {
  if (search.correct) return;
  ++row.wrong;
  if (!search.found) return;
  if (truth_energy < estimate_energy) ++row.truth_lower;
  if (search.best_correct_hypothesis_rank >= 0)
    ++row.correct_hypothesis_available;
  ranks->push_back(search.truth_rank_candidates);
  rotations->push_back(search.rotation_error_deg);
  translations->push_back(search.translation_error_mm);
}

ProbeGroupRow Summarise(
    const std::string& name, const std::vector<EnergyProbeRecord>& records,
    const std::function<bool(const EnergyProbeRecord&)>& member) {
  ProbeGroupRow row;
  row.group = name;
  std::vector<double> ranks[2], rotations[2], translations[2];
  for (const EnergyProbeRecord& r : records) {
    if (!member(r)) continue;
    ++row.instances;
    AddSearch(row.a, r.a, r.truth_energy_a, r.a.estimate_energy_a, &ranks[0],
              &rotations[0], &translations[0]);
    AddSearch(row.b, r.b, r.truth_energy_b, r.b.estimate_energy_b, &ranks[1],
              &rotations[1], &translations[1]);
    if (!r.a.correct && r.a.found) {
      const PathShape shape = DescribePath(r.a.path_energy_a);
      row.a.path_descends += shape.descends;
      row.a.path_barrier += shape.barrier;
    }
    if (!r.b.correct && r.b.found) {
      const PathShape shape = DescribePath(r.b.path_energy_b);
      row.b.path_descends += shape.descends;
      row.b.path_barrier += shape.barrier;
    }
  }
  ProbeGroupRow::Search* searches[2] = {&row.a, &row.b};
  for (int s = 0; s < 2; ++s) {
    searches[s]->median_truth_rank_candidates = Quantile(ranks[s], 0.5);
    searches[s]->median_rotation_error_deg = Quantile(rotations[s], 0.5);
    searches[s]->median_translation_error_mm = Quantile(translations[s], 0.5);
  }
  return row;
}

}  // namespace

std::vector<ProbeGroupRow> SummariseProbe(
    const std::vector<EnergyProbeRecord>& records, double occlusion_split) {
  std::vector<ProbeGroupRow> rows;
  rows.push_back(
      Summarise("all", records, [](const EnergyProbeRecord&) { return true; }));
  char below[64], above[64];
  std::snprintf(below, sizeof(below), "occl < %.0f%%", 100 * occlusion_split);
  std::snprintf(above, sizeof(above), "occl >= %.0f%%", 100 * occlusion_split);
  for (const char* range : {below, above}) {
    const bool low = range == below;
    auto in_range = [=](const EnergyProbeRecord& r) {
      return (1.0 - r.visib_fract < occlusion_split) == low;
    };
    rows.push_back(Summarise(std::string(range) + ", only a right", records,
                             [&](const EnergyProbeRecord& r) {
                               return in_range(r) && r.a.correct &&
                                      !r.b.correct;
                             }));
    rows.push_back(Summarise(std::string(range) + ", only b right", records,
                             [&](const EnergyProbeRecord& r) {
                               return in_range(r) && !r.a.correct &&
                                      r.b.correct;
                             }));
    rows.push_back(Summarise(std::string(range) + ", both wrong", records,
                             [&](const EnergyProbeRecord& r) {
                               return in_range(r) && !r.a.correct &&
                                      !r.b.correct;
                             }));
  }
  return rows;
}

std::string ProbeGroupTable(const std::vector<ProbeGroupRow>& rows,
                            const std::string& name_a,
                            const std::string& name_b) {
  std::ostringstream out;
  out << "a = " << name_a << ", b = " << name_b
      << "; of each search's wrong estimates: E(truth) < E(est) under its "
         "own energy, a correct hypothesis among its hypotheses, median "
         "rank of the truth among its refined candidates, median error, the "
         "energy along truth -> estimate descending / with a barrier\n";
  char line[512];
  std::snprintf(line, sizeof(line),
                "%-28s %5s | %5s %6s %6s %5s %8s %8s %5s %5s | %5s %6s %6s "
                "%5s %8s %8s %5s %5s\n",
                "group", "inst", "a:wr", "E_t<E", "hypOK", "rank", "deg", "mm",
                "desc", "barr", "b:wr", "E_t<E", "hypOK", "rank", "deg", "mm",
                "desc", "barr");
  out << line;
  for (const ProbeGroupRow& row : rows) {
    std::snprintf(line, sizeof(line), "%-28s %5d |", row.group.c_str(),
                  row.instances);
    out << line;
    for (const ProbeGroupRow::Search* s : {&row.a, &row.b}) {
      std::snprintf(
          line, sizeof(line), " %5d %6d %6d %5.1f %8.1f %8.1f %5d %5d |",
          s->wrong, s->truth_lower, s->correct_hypothesis_available,
          s->median_truth_rank_candidates, s->median_rotation_error_deg,
          s->median_translation_error_mm, s->path_descends, s->path_barrier);
      out << line;
    }
    out << '\n';
  }
  return out.str();
}

namespace {

// A table's first column: the energy's name in 16 characters.
void NameCell(std::ostringstream& out, const std::string& name) {
  char cell[32];
  std::snprintf(cell, sizeof(cell), "%-16s", name.substr(0, 16).c_str());
  out << cell;
}

// profile[i] of instance r for energy e (0: a, 1: b) along `axis`.
std::vector<double> AxisProfile(const EnergyProbeRecord& r, int energy,
                                int axis, size_t n) {
  const std::vector<double>& all =
      energy == 0 ? r.profile_energy_a : r.profile_energy_b;
  return std::vector<double>(all.begin() + axis * n,
                             all.begin() + (axis + 1) * n);
}

// The index of `value` in `values`; -1 when it is none of them.
int IndexOf(const std::vector<double>& values, double value) {
  const auto at = std::find(values.begin(), values.end(), value);
  return at == values.end() ? -1 : static_cast<int>(at - values.begin());
}

// The k > 0 of `offsets` whose -k is one of them too.
std::vector<double> PairedPositiveOffsets(const std::vector<double>& offsets) {
  std::vector<double> ks;
  for (const double k : offsets) {
    if (k > 0.0 && IndexOf(offsets, -k) >= 0) ks.push_back(k);
  }
  return ks;
}

bool HasProfiles(const EnergyProbeRecord& r, size_t n) {
  return n > 0 && r.profile_energy_a.size() == kPoseTangentSize * n &&
         r.profile_energy_b.size() == kPoseTangentSize * n;
}

std::vector<double> Normalised(std::vector<double> values) {
  const auto [low, high] = std::minmax_element(values.begin(), values.end());
  const double min = *low, range = *high - *low;
  for (double& v : values) v = range > 0.0 ? (v - min) / range : 0.0;
  return values;
}

}  // namespace

std::string ProbeProfileTable(const std::vector<EnergyProbeRecord>& records,
                              const std::vector<double>& offsets_px,
                              const std::string& name_a,
                              const std::string& name_b) {
  const size_t n = offsets_px.size();
  std::ostringstream out;
  int count = 0;
  for (const EnergyProbeRecord& r : records) count += HasProfiles(r, n);
  out << "around the truth, " << count
      << " instances: median |offset| of the lowest sample (px), share "
         "lowest at the truth, mean interior local minima\n";
  char line[256];
  NameCell(out, "energy");
  for (const char* axis : kTangentAxisNames) {
    std::snprintf(line, sizeof(line), " | %-18s", axis);
    out << line;
  }
  out << '\n';
  for (int e = 0; e < 2; ++e) {
    NameCell(out, e == 0 ? name_a : name_b);
    for (int axis = 0; axis < kPoseTangentSize; ++axis) {
      std::vector<double> argmins;
      int at_truth = 0, minima = 0;
      for (const EnergyProbeRecord& r : records) {
        if (!HasProfiles(r, n)) continue;
        const ProfileShape shape =
            DescribeProfile(offsets_px, AxisProfile(r, e, axis, n));
        argmins.push_back(std::abs(shape.argmin_offset));
        at_truth += shape.argmin_offset == 0.0;
        minima += shape.interior_minima;
      }
      std::snprintf(line, sizeof(line), " | %4.1f %5.2f %6.2f  ",
                    Quantile(argmins, 0.5),
                    count > 0 ? static_cast<double>(at_truth) / count : 0.0,
                    count > 0 ? static_cast<double>(minima) / count : 0.0);
      out << line;
    }
    out << '\n';
  }
  return out.str();
}

std::string ProbeDepthShiftTable(const std::vector<EnergyProbeRecord>& records,
                                 const std::vector<double>& shifts_px,
                                 const std::vector<double>& profile_offsets_px,
                                 const std::string& name_a,
                                 const std::string& name_b) {
  const size_t n = profile_offsets_px.size();
  const std::vector<double> ks = PairedPositiveOffsets(shifts_px);
  int count = 0;
  for (const EnergyProbeRecord& r : records)
    count += r.depth_shift_energy_a.size() == shifts_px.size();
  std::ostringstream out;
  out << "depth at the truth, " << count
      << " instances: median E(observed k px behind) - E(k px in front) "
         "(shift), and E(pose k px in front) - E(k px behind) (tz profile)\n";
  char line[256];
  NameCell(out, "energy");
  for (const double k : ks) {
    std::snprintf(line, sizeof(line), " | k=%-4g shift   pose", k);
    out << line;
  }
  out << '\n';
  for (int e = 0; e < 2; ++e) {
    NameCell(out, e == 0 ? name_a : name_b);
    for (const double k : ks) {
      const int plus = IndexOf(shifts_px, k), minus = IndexOf(shifts_px, -k);
      const int front = IndexOf(profile_offsets_px, -k);
      const int behind = IndexOf(profile_offsets_px, k);
      std::vector<double> shift, pose;
      for (const EnergyProbeRecord& r : records) {
        const std::vector<double>& shifted =
            e == 0 ? r.depth_shift_energy_a : r.depth_shift_energy_b;
        if (shifted.size() == shifts_px.size())
          shift.push_back(shifted[plus] - shifted[minus]);
        if (front >= 0 && behind >= 0 && HasProfiles(r, n)) {
          const std::vector<double> tz = AxisProfile(r, e, 5, n);
          pose.push_back(tz[front] - tz[behind]);
        }
      }
      char pose_text[32] = "-";
      if (!pose.empty())
        std::snprintf(pose_text, sizeof(pose_text), "%.3f",
                      Quantile(pose, 0.5));
      std::snprintf(line, sizeof(line), " | %11.3f %6s", Quantile(shift, 0.5),
                    pose_text);
      out << line;
    }
    out << '\n';
  }
  return out.str();
}

std::string ProbeChannelSwapTable(const std::vector<EnergyProbeRecord>& records,
                                  const std::vector<double>& offsets_px,
                                  const std::string& name_a) {
  const size_t n = offsets_px.size();
  const std::vector<double> ks = PairedPositiveOffsets(offsets_px);
  const auto has_swaps = [&](const EnergyProbeRecord& r) {
    return HasProfiles(r, n) &&
           r.channel_swap_energy_a.size() ==
               CnnEnergy::kNumChannels * kPoseTangentSize * n;
  };
  int count = 0;
  for (const EnergyProbeRecord& r : records) count += has_swaps(r);
  std::ostringstream out;
  out << "channels of " << name_a << ", " << count
      << " instances: mean signed offset of the lowest sample (px) with all "
         "channels or one moved with the pose, and along tz the median "
         "E(tz - k) - E(tz + k)\n";
  char line[256];
  NameCell(out, "moved");
  for (const char* axis : kTangentAxisNames) {
    std::snprintf(line, sizeof(line), " %6s", axis);
    out << line;
  }
  out << " |";
  for (const double k : ks) {
    std::snprintf(line, sizeof(line), " tz k=%-3g", k);
    out << line;
  }
  out << '\n';
  // Row -1: E_a's own profile; row c: channel c moved alone.
  for (int c = -1; c < CnnEnergy::kNumChannels; ++c) {
    NameCell(out, c < 0 ? "all channels" : kCnnChannelNames[c]);
    const auto profile = [&](const EnergyProbeRecord& r, int axis) {
      return c < 0 ? AxisProfile(r, 0, axis, n)
                   : ChannelSwapProfile(r, c, axis, n);
    };
    for (int axis = 0; axis < kPoseTangentSize; ++axis) {
      double sum = 0.0;
      for (const EnergyProbeRecord& r : records) {
        if (!has_swaps(r)) continue;
        sum += DescribeProfile(offsets_px, profile(r, axis)).argmin_offset;
      }
      std::snprintf(line, sizeof(line), " %6.2f",
                    count > 0 ? sum / count : 0.0);
      out << line;
    }
    out << " |";
    for (const double k : ks) {
      std::vector<double> asymmetry;
      for (const EnergyProbeRecord& r : records) {
        if (!has_swaps(r)) continue;
        const std::vector<double> tz = profile(r, 5);
        asymmetry.push_back(tz[IndexOf(offsets_px, -k)] -
                            tz[IndexOf(offsets_px, k)]);
      }
      std::snprintf(line, sizeof(line), " %8.3f", Quantile(asymmetry, 0.5));
      out << line;
    }
    out << '\n';
  }
  return out.str();
}

std::string ProbeEstimateSwapTable(
    const std::vector<EnergyProbeRecord>& records, const std::string& name_a) {
  constexpr int kChannels = CnnEnergy::kNumChannels;
  std::vector<const EnergyProbeRecord*> preferred;
  for (const EnergyProbeRecord& r : records) {
    if (r.a.correct || r.swap_to_estimate_a.size() != kChannels ||
        r.swap_to_truth_a.size() != kChannels)
      continue;
    if (r.truth_network_energy_a > r.estimate_network_energy_a)
      preferred.push_back(&r);
  }
  std::ostringstream out;
  out << "channels of " << name_a << " at its " << preferred.size()
      << " wrong estimates it prefers to the truth: median share of the gap "
         "f(truth) - f(estimate) one channel carries moved alone to the "
         "estimate's, takes back moved alone to the truth's, and the "
         "estimates it alone undoes\n";
  char line[256];
  NameCell(out, "channel");
  out << "  carried  taken back  undoes\n";
  for (int c = 0; c < kChannels; ++c) {
    std::vector<double> carried, taken_back;
    int undoes = 0;
    for (const EnergyProbeRecord* r : preferred) {
      const double f_truth = r->truth_network_energy_a;
      const double f_estimate = r->estimate_network_energy_a;
      const double gap = f_truth - f_estimate;
      carried.push_back((f_truth - r->swap_to_estimate_a[c]) / gap);
      taken_back.push_back((r->swap_to_truth_a[c] - f_estimate) / gap);
      undoes += r->swap_to_truth_a[c] > f_truth;
    }
    NameCell(out, kCnnChannelNames[c]);
    if (preferred.empty()) {
      out << "        -           -       0\n";
      continue;
    }
    std::snprintf(line, sizeof(line), " %8.2f %11.2f %7d\n",
                  Quantile(carried, 0.5), Quantile(taken_back, 0.5), undoes);
    out << line;
  }
  return out.str();
}

namespace {

const cv::Scalar kBlack(0, 0, 0);
const cv::Scalar kGrid(225, 225, 225);
const cv::Scalar kColors[2] = {cv::Scalar(190, 100, 30),
                               cv::Scalar(40, 40, 210)};

void Text(cv::Mat& canvas, const std::string& text, int x, int y, double scale,
          const cv::Scalar& color = kBlack) {
  int baseline = 0;
  const cv::Size size =
      cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, scale, 1, &baseline);
  cv::putText(canvas, text, cv::Point(x - size.width / 2, y + size.height / 2),
              cv::FONT_HERSHEY_SIMPLEX, scale, color, 1, cv::LINE_AA);
}

// curves[e][i]: the normalised samples of every instance at x[i]; draws
// their median (thick) and quartiles (thin) in [x0, x1] x [y0, y1].
void Panel(cv::Mat& canvas, cv::Rect box, const std::string& title,
           const std::vector<double>& x, const char* x_format,
           const std::vector<std::vector<std::vector<double>>>& curves) {
  const int x0 = box.x, x1 = box.x + box.width, y0 = box.y,
            y1 = box.y + box.height;
  Text(canvas, title, (x0 + x1) / 2, y0 - 14, 0.45);
  for (int tenth = 0; tenth <= 10; tenth += 2) {
    const int y = y1 - (y1 - y0) * tenth / 10;
    cv::line(canvas, {x0, y}, {x1, y}, kGrid, 1);
    char label[16];
    std::snprintf(label, sizeof(label), "%.1f", tenth / 10.0);
    Text(canvas, label, x0 - 18, y, 0.35);
  }
  cv::rectangle(canvas, box, kBlack, 1);
  const double x_low = x.front(), x_high = x.back();
  auto px = [&](double value) {
    return x_high > x_low
               ? static_cast<int>(std::lround(x0 + (x1 - x0) * (value - x_low) /
                                                       (x_high - x_low)))
               : (x0 + x1) / 2;
  };
  for (size_t i = 0; i < x.size(); i += std::max<size_t>(1, x.size() / 5)) {
    char label[16];
    std::snprintf(label, sizeof(label), x_format, x[i]);
    Text(canvas, label, px(x[i]), y1 + 12, 0.35);
  }
  for (size_t e = 0; e < curves.size(); ++e) {
    if (curves[e].empty() || curves[e][0].empty()) continue;
    for (const double q : {0.25, 0.5, 0.75}) {
      std::vector<cv::Point> points;
      for (size_t i = 0; i < x.size(); ++i) {
        const double value = Quantile(curves[e][i], q);
        points.emplace_back(
            px(x[i]), static_cast<int>(std::lround(y1 - (y1 - y0) * value)));
      }
      cv::polylines(canvas, points, false, kColors[e], q == 0.5 ? 2 : 1,
                    cv::LINE_AA);
    }
  }
}

void Legend(cv::Mat& canvas, const std::string& name_a,
            const std::string& name_b, int y) {
  Text(canvas, "median (thick), quartiles (thin) of (E - min) / (max - min)",
       canvas.cols / 2, y, 0.45);
  Text(canvas, name_a, canvas.cols / 2 - 150, y + 20, 0.45, kColors[0]);
  Text(canvas, name_b, canvas.cols / 2 + 150, y + 20, 0.45, kColors[1]);
}

}  // namespace

cv::Mat DrawProbeProfiles(const std::vector<EnergyProbeRecord>& records,
                          const std::vector<double>& offsets_px,
                          const std::string& name_a,
                          const std::string& name_b) {
  const size_t n = offsets_px.size();
  if (n < 2) throw Error("DrawProbeProfiles: need at least 2 offsets");
  cv::Mat canvas(620, 1200, CV_8UC3, cv::Scalar(255, 255, 255));
  int count = 0;
  for (const EnergyProbeRecord& r : records) count += HasProfiles(r, n);
  Text(canvas,
       "energy around the truth along the Ceres stage's tangent axes (px of "
       "motion), " +
           std::to_string(count) + " instances",
       600, 16, 0.55);
  Legend(canvas, name_a, name_b, 40);
  for (int axis = 0; axis < kPoseTangentSize; ++axis) {
    std::vector<std::vector<std::vector<double>>> curves(
        2, std::vector<std::vector<double>>(n));
    for (const EnergyProbeRecord& r : records) {
      if (!HasProfiles(r, n)) continue;
      for (int e = 0; e < 2; ++e) {
        const std::vector<double> normalised =
            Normalised(AxisProfile(r, e, axis, n));
        for (size_t i = 0; i < n; ++i) curves[e][i].push_back(normalised[i]);
      }
    }
    const cv::Rect box(60 + (axis % 3) * 390, 110 + (axis / 3) * 260, 330, 200);
    Panel(canvas, box, kTangentAxisNames[axis], offsets_px, "%.0f", curves);
  }
  return canvas;
}

cv::Mat DrawProbePaths(const std::vector<EnergyProbeRecord>& records,
                       const std::string& name_a, const std::string& name_b) {
  cv::Mat canvas(380, 900, CV_8UC3, cv::Scalar(255, 255, 255));
  Text(canvas, "energy from the truth (t = 0) to a wrong estimate (t = 1)", 450,
       16, 0.55);
  Legend(canvas, name_a, name_b, 40);
  for (int s = 0; s < 2; ++s) {
    std::vector<double> t;
    std::vector<std::vector<std::vector<double>>> curves(2);
    int count = 0;
    for (const EnergyProbeRecord& r : records) {
      const ProbedSearch& search = s == 0 ? r.a : r.b;
      if (search.correct || search.path_energy_a.size() < 2) continue;
      const size_t n = search.path_energy_a.size();
      if (t.empty()) {
        for (size_t i = 0; i < n; ++i) t.push_back(double(i) / (n - 1));
        for (auto& curve : curves) curve.assign(n, {});
      }
      if (n != t.size()) continue;
      ++count;
      const std::vector<double> e[2] = {Normalised(search.path_energy_a),
                                        Normalised(search.path_energy_b)};
      for (int k = 0; k < 2; ++k)
        for (size_t i = 0; i < n; ++i) curves[k][i].push_back(e[k][i]);
    }
    const std::string title = std::string("the search by ") +
                              (s == 0 ? name_a : name_b) + ": " +
                              std::to_string(count) + " wrong";
    if (t.empty()) {
      Text(canvas, title + " (none)", 240 + s * 440, 200, 0.45);
      continue;
    }
    Panel(canvas, cv::Rect(60 + s * 440, 110, 360, 220), title, t, "%.1f",
          curves);
  }
  return canvas;
}

}  // namespace posesynth
