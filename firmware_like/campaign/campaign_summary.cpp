#include "campaign/campaign_summary.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace labmm::firmware::campaign {

using nlohmann::json;

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const double h = (static_cast<double>(v.size()) - 1.0) * p;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (h - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

std::pair<double, double> wilson_interval(std::uint64_t k, std::uint64_t n) {
  if (n == 0) return {0.0, 1.0};
  const double z = 1.959963984540054;
  const double nn = static_cast<double>(n);
  const double phat = static_cast<double>(k) / nn;
  const double denom = 1.0 + z * z / nn;
  const double centre = (phat + z * z / (2.0 * nn)) / denom;
  const double half = z * std::sqrt(phat * (1.0 - phat) / nn + z * z / (4.0 * nn * nn)) / denom;
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

CampaignSummary summarise(const std::vector<TrialRecord>& records) {
  CampaignSummary s;
  double wall = 0.0;
  std::vector<double> rss_mb;
  for (const TrialRecord& r : records) {
    ++s.trials;
    wall += r.wall_time_s;
    if (r.peak_rss_mb) rss_mb.push_back(*r.peak_rss_mb);
    if (!r.ok) {
      ++s.grasp_trials;
      ++s.failed_trials;
      ++s.outcomes["failed"];
      s.failed_trial_indices.push_back(r.trial);
      s.trial_outcomes.emplace_back(r.trial, "failed");
      continue;
    }
    ++s.completed_trials;
    const json& j = r.result;
    const std::string outcome = j["outcome"].get<std::string>();
    ++s.outcomes[outcome];
    s.trial_outcomes.emplace_back(r.trial, outcome);
    const bool present = !j.contains("object_present") || j["object_present"].get<bool>();
    if (present) {
      ++s.grasp_trials;
      if (j["grasp_success"].get<bool>()) ++s.grasp_successes;
    } else {
      ++s.absent_trials;
      if (outcome == "lost_object" && j["perception"]["false_positives"].get<std::uint64_t>() == 0)
        ++s.absent_correct;
    }
    s.sim_time_s_total += j["sim_time_s"].get<double>();
    const json& p = j["perception"];
    s.frames += p["frames"].get<std::uint64_t>();
    s.true_positives += p["true_positives"].get<std::uint64_t>();
    s.false_positives += p["false_positives"].get<std::uint64_t>();
    s.false_negatives += p["false_negatives"].get<std::uint64_t>();
    s.true_negatives += p["true_negatives"].get<std::uint64_t>();
    if (p.contains("partial_frames")) s.partial_frames += p["partial_frames"].get<std::uint64_t>();
    s.tracking_frames += p["tracking_frames"].get<std::uint64_t>();
    s.tracking_ok_frames += p["tracking_ok_frames"].get<std::uint64_t>();
    for (const json& v : p["pose_error_mm"]) s.pose_errors_mm.push_back(v.get<double>());
    for (const json& v : p["latency_ms"]) s.latencies_ms.push_back(v.get<double>());
  }
  std::sort(s.trial_outcomes.begin(), s.trial_outcomes.end());
  if (s.trials > 0) {
    s.trial_wall_time_s_mean = wall / static_cast<double>(s.trials);
  }
  if (!rss_mb.empty()) {
    s.trial_peak_rss_mb_max = *std::max_element(rss_mb.begin(), rss_mb.end());
    s.trial_peak_rss_mb_p95 = percentile(rss_mb, 0.95);
  }
  if (s.grasp_trials > 0) {
    s.grasp_success_rate =
        static_cast<double>(s.grasp_successes) / static_cast<double>(s.grasp_trials);
    std::tie(s.grasp_success_ci95_low, s.grasp_success_ci95_high) =
        wilson_interval(s.grasp_successes, s.grasp_trials);
  }
  const auto ratio = [](std::uint64_t a, std::uint64_t b) -> std::optional<double> {
    if (b == 0) return std::nullopt;
    return static_cast<double>(a) / static_cast<double>(b);
  };
  s.tracking_accuracy = ratio(s.tracking_ok_frames, s.tracking_frames);
  s.precision = ratio(s.true_positives, s.true_positives + s.false_positives);
  s.recall = ratio(s.true_positives, s.true_positives + s.false_negatives);
  if (!s.pose_errors_mm.empty()) {
    const auto& e = s.pose_errors_mm;
    s.pose_error_mm_mean = std::accumulate(e.begin(), e.end(), 0.0) / static_cast<double>(e.size());
    s.pose_error_mm_p50 = percentile(e, 0.5);
    s.pose_error_mm_p95 = percentile(e, 0.95);
    s.pose_error_mm_max = *std::max_element(e.begin(), e.end());
  }
  if (!s.latencies_ms.empty()) {
    const auto& l = s.latencies_ms;
    s.detection_latency_ms_p50 = percentile(l, 0.5);
    s.detection_latency_ms_p99 = percentile(l, 0.99);
    const double mean = std::accumulate(l.begin(), l.end(), 0.0) / static_cast<double>(l.size());
    if (mean > 0.0) s.perception_fps = 1000.0 / mean;
  }
  return s;
}

json CampaignSummary::to_json() const {
  const auto opt = [](const std::optional<double>& v) -> json {
    return v ? json(*v) : json(nullptr);
  };
  return {{"trials", trials},
          {"completed_trials", completed_trials},
          {"failed_trials", failed_trials},
          {"failed_trial_indices", failed_trial_indices},
          {"outcomes", outcomes},
          {"grasp_success_rate", opt(grasp_success_rate)},
          {"grasp_success_rate_ci95", {grasp_success_ci95_low, grasp_success_ci95_high}},
          {"grasp_trials", grasp_trials},
          {"absent_trials", absent_trials},
          {"absent_correct", absent_correct},
          {"tracking_accuracy", opt(tracking_accuracy)},
          {"pose_error_mm_mean", opt(pose_error_mm_mean)},
          {"pose_error_mm_p50", opt(pose_error_mm_p50)},
          {"pose_error_mm_p95", opt(pose_error_mm_p95)},
          {"pose_error_mm_max", opt(pose_error_mm_max)},
          {"detection_latency_ms_p50", opt(detection_latency_ms_p50)},
          {"detection_latency_ms_p99", opt(detection_latency_ms_p99)},
          {"precision", opt(precision)},
          {"recall", opt(recall)},
          {"perception_fps", opt(perception_fps)},
          {"frames", frames},
          {"detection_counts",
           {{"true_positives", true_positives},
            {"false_positives", false_positives},
            {"false_negatives", false_negatives},
            {"true_negatives", true_negatives},
            {"partial_frames", partial_frames}}},
          {"tracking_frames", tracking_frames},
          {"tracking_ok_frames", tracking_ok_frames},
          {"sim_time_s_total", sim_time_s_total},
          {"trial_wall_time_s_mean", trial_wall_time_s_mean},
          {"trial_peak_rss_mb_max", opt(trial_peak_rss_mb_max)},
          {"trial_peak_rss_mb_p95", opt(trial_peak_rss_mb_p95)}};
}

}  // namespace labmm::firmware::campaign
