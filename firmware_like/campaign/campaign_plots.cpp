#include "campaign/campaign_plots.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace labmm::firmware::campaign {

namespace {

constexpr int kWidth = 800;
constexpr int kHeight = 480;
constexpr int kLeft = 70, kRight = 20, kTop = 40, kBottom = 60;
const cv::Scalar kInk(40, 40, 40);
const cv::Scalar kGrid(225, 225, 225);
const cv::Scalar kBar(180, 119, 31);  // BGR: a steady blue

void text(cv::Mat& img, const std::string& s, cv::Point at, double scale = 0.45,
          const cv::Scalar& colour = kInk) {
  cv::putText(img, s, at, cv::FONT_HERSHEY_SIMPLEX, scale, colour, 1, cv::LINE_AA);
}

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, std::fabs(v) >= 100 ? "%.0f" : "%.3g", v);
  return buf;
}

// A "nice" axis step (1, 2 or 5 × 10^k) giving about `ticks` ticks over span.
double nice_step(double span, int ticks) {
  const double raw = span / ticks;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (raw <= m * mag) return m * mag;
  }
  return 10.0 * mag;
}

cv::Scalar outcome_colour(const std::string& outcome) {
  static const std::map<std::string, cv::Scalar> colours = {
      {"success", {80, 175, 76}},         {"lost_object", {0, 152, 255}},
      {"unreachable", {176, 39, 156}},    {"planning_failed", {183, 58, 103}},
      {"protective_stop", {54, 67, 244}}, {"aborted", {139, 125, 96}},
      {"timeout", {7, 193, 255}},         {"failed", {0, 0, 0}}};
  const auto it = colours.find(outcome);
  return it != colours.end() ? it->second : cv::Scalar(158, 158, 158);
}

}  // namespace

bool plot_histogram(const std::string& path, const std::vector<double>& values,
                    const std::string& title, const std::string& x_label, int bins, double x_max,
                    const std::vector<Marker>& markers) {
  cv::Mat img(kHeight, kWidth, CV_8UC3, cv::Scalar(255, 255, 255));
  text(img, title + " (n = " + std::to_string(values.size()) + ")", {kLeft, 25}, 0.6);
  if (x_max <= 0.0) {
    double hi = 0.0;
    for (double v : values) hi = std::max(hi, v);
    for (const Marker& m : markers) hi = std::max(hi, m.value);
    x_max = hi > 0.0 ? hi * 1.05 : 1.0;
  }
  bins = std::max(bins, 1);
  std::vector<std::uint64_t> counts(static_cast<std::size_t>(bins), 0);
  std::uint64_t beyond = 0;
  for (double v : values) {
    if (!(v >= 0.0)) continue;
    const auto b = static_cast<std::size_t>(v / x_max * bins);
    if (b >= counts.size()) {
      ++beyond;
    } else {
      ++counts[b];
    }
  }
  const std::uint64_t top =
      std::max<std::uint64_t>(1, *std::max_element(counts.begin(), counts.end()));
  const int pw = kWidth - kLeft - kRight, ph = kHeight - kTop - kBottom;
  const auto px = [&](double x) { return kLeft + static_cast<int>(std::lround(x / x_max * pw)); };
  const auto py = [&](double c) {
    return kTop + ph - static_cast<int>(std::lround(c / static_cast<double>(top) * ph));
  };
  const double ystep = nice_step(static_cast<double>(top), 5);
  for (double y = 0.0; y <= static_cast<double>(top) + 1e-9; y += ystep) {
    cv::line(img, {kLeft, py(y)}, {kLeft + pw, py(y)}, kGrid, 1);
    text(img, number(y), {8, py(y) + 4});
  }
  for (int b = 0; b < bins; ++b) {
    const int x0 = px(x_max * b / bins), x1 = px(x_max * (b + 1) / bins);
    const auto c = static_cast<double>(counts[static_cast<std::size_t>(b)]);
    if (c > 0) cv::rectangle(img, {x0 + 1, py(c)}, {std::max(x0 + 1, x1 - 1), py(0)}, kBar, -1);
  }
  cv::line(img, {kLeft, kTop + ph}, {kLeft + pw, kTop + ph}, kInk, 1);
  cv::line(img, {kLeft, kTop}, {kLeft, kTop + ph}, kInk, 1);
  const double xstep = nice_step(x_max, 8);
  for (double x = 0.0; x <= x_max + 1e-12; x += xstep) {
    cv::line(img, {px(x), kTop + ph}, {px(x), kTop + ph + 5}, kInk, 1);
    text(img, number(x), {px(x) - 10, kTop + ph + 20});
  }
  text(img, x_label, {kLeft + pw / 2 - 60, kHeight - 15}, 0.5);
  int label_y = kTop + 15;
  for (const Marker& m : markers) {
    if (m.value < 0.0 || m.value > x_max) continue;
    cv::line(img, {px(m.value), kTop}, {px(m.value), kTop + ph}, cv::Scalar(40, 40, 220), 2);
    int baseline = 0;
    const int w = cv::getTextSize(m.label, cv::FONT_HERSHEY_SIMPLEX, 0.45, 1, &baseline).width;
    // Right of the line when it fits, else left of it.
    const int x = px(m.value) + 5 + w < kWidth ? px(m.value) + 5 : px(m.value) - 5 - w;
    text(img, m.label, {x, label_y}, 0.45, cv::Scalar(40, 40, 220));
    label_y += 18;
  }
  if (beyond > 0) {
    text(img, std::to_string(beyond) + " beyond " + number(x_max), {kWidth - 170, kTop - 5});
  }
  return cv::imwrite(path, img);
}

bool plot_outcomes(const std::string& path,
                   const std::vector<std::pair<std::uint64_t, std::string>>& trial_outcomes) {
  const std::size_t n = std::max<std::size_t>(trial_outcomes.size(), 1);
  const int per_row = static_cast<int>(std::min<std::size_t>(50, n));
  const int rows = static_cast<int>((n + static_cast<std::size_t>(per_row) - 1) /
                                    static_cast<std::size_t>(per_row));
  const int cell = std::clamp(700 / per_row, 6, 40);
  std::map<std::string, std::uint64_t> totals;
  for (const auto& [i, o] : trial_outcomes) ++totals[o];
  const int legend_h = 22 * static_cast<int>(totals.size()) + 10;
  const int width = std::max(kLeft + per_row * cell + kRight, 420);
  const int height = kTop + rows * cell + 20 + legend_h;
  cv::Mat img(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  text(img,
       "Per-trial outcomes (" + std::to_string(trial_outcomes.size()) + " trials, " +
           std::to_string(per_row) + " per row)",
       {10, 25}, 0.6);
  for (std::size_t k = 0; k < trial_outcomes.size(); ++k) {
    const int r = static_cast<int>(k) / per_row, c = static_cast<int>(k) % per_row;
    const cv::Point p0(kLeft + c * cell, kTop + r * cell);
    cv::rectangle(img, p0, p0 + cv::Point(cell - 2, cell - 2),
                  outcome_colour(trial_outcomes[k].second), -1);
    if (c == 0) text(img, std::to_string(trial_outcomes[k].first), {8, p0.y + cell - 4}, 0.4);
  }
  int y = kTop + rows * cell + 30;
  for (const auto& [o, count] : totals) {
    cv::rectangle(img, {kLeft, y - 12}, {kLeft + 14, y + 2}, outcome_colour(o), -1);
    text(img, o + ": " + std::to_string(count), {kLeft + 22, y});
    y += 22;
  }
  return cv::imwrite(path, img);
}

bool write_campaign_plots(const std::string& dir, const CampaignSummary& s) {
  bool ok = plot_histogram(dir + "/pose_error.png", s.pose_errors_mm,
                           "Pose error per true-positive frame", "translation error [mm]", 60, 0.0,
                           {{1.0, "labmm goal 1.0 mm"}, {5.3, "source mean 5.3 mm"}});
  ok =
      plot_histogram(dir + "/latency.png", s.latencies_ms, "Pose-update latency per frame",
                     "latency [ms]", 60, 0.0,
                     {{5.0, "labmm goal p50 5 ms"},
                      {s.detection_latency_ms_p50.value_or(-1.0),
                       "labmm p50 " + number(s.detection_latency_ms_p50.value_or(0.0)) + " ms"}}) &&
      ok;
  ok = plot_outcomes(dir + "/outcomes.png", s.trial_outcomes) && ok;
  return ok;
}

}  // namespace labmm::firmware::campaign
