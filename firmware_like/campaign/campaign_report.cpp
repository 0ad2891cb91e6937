#include "campaign/campaign_report.hpp"

#include <algorithm>
#include <cstdio>

namespace labmm::firmware::campaign {

namespace {

std::string fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::string percent(const std::optional<double>& v) {
  return v ? fixed(100.0 * *v, 2) + " %" : "n/a";
}

std::string with_unit(const std::optional<double>& v, int digits, const char* unit) {
  return v ? fixed(*v, digits) + " " + unit : "n/a";
}

std::optional<bool> at_least(const std::optional<double>& v, double goal) {
  if (!v) return std::nullopt;
  return *v >= goal;
}

std::optional<bool> at_most(const std::optional<double>& v, double goal) {
  if (!v) return std::nullopt;
  return *v <= goal;
}

std::string met_text(const std::optional<bool>& m) {
  return m ? (*m ? "met" : "NOT met") : "n/a";
}

}  // namespace

std::vector<MetricRow> metric_rows(const CampaignSummary& s) {
  return {
      {"tracking_accuracy", "tracking accuracy (pose error <= 6 mm before occlusion)", "98.4 %",
       ">= 99.8 %", percent(s.tracking_accuracy), at_least(s.tracking_accuracy, 0.998)},
      {"grasp_success_rate", "grasp success rate", "96.7 %", ">= 99.5 %",
       percent(s.grasp_success_rate), at_least(s.grasp_success_rate, 0.995)},
      {"pose_error_mm_mean", "pose estimation error (mean)", "5.3 mm", "<= 1.0 mm",
       with_unit(s.pose_error_mm_mean, 2, "mm"), at_most(s.pose_error_mm_mean, 1.0)},
      {"detection_latency_ms_p50", "detection latency per frame (p50)", "71 ms", "<= 5 ms",
       with_unit(s.detection_latency_ms_p50, 2, "ms"), at_most(s.detection_latency_ms_p50, 5.0)},
      {"precision", "detection precision", "98.1 %", ">= 99.9 %", percent(s.precision),
       at_least(s.precision, 0.999)},
      {"recall", "detection recall", "97.5 %", ">= 99.5 %", percent(s.recall),
       at_least(s.recall, 0.995)},
      {"perception_fps", "perception throughput (one core)", "about 68 FPS", ">= 200 FPS",
       with_unit(s.perception_fps, 0, "FPS"), at_least(s.perception_fps, 200.0)},
  };
}

std::string format_table(const std::vector<MetricRow>& rows) {
  const std::vector<std::string> head = {"metric", "source", "labmm goal", "labmm", "goal"};
  std::vector<std::size_t> w(head.size());
  for (std::size_t c = 0; c < head.size(); ++c) w[c] = head[c].size();
  for (const MetricRow& r : rows) {
    const std::string cells[] = {r.metric, r.source, r.goal, r.labmm, met_text(r.met)};
    for (std::size_t c = 0; c < head.size(); ++c) w[c] = std::max(w[c], cells[c].size());
  }
  const auto line = [&](const std::vector<std::string>& cells) {
    // append() rather than operator+ chains: GCC 12 -O3 reports a false -Wrestrict on those.
    std::string out = "|";
    for (std::size_t c = 0; c < cells.size(); ++c) {
      out.append(" ").append(cells[c]).append(w[c] - cells[c].size(), ' ').append(" |");
    }
    out.append("\n");
    return out;
  };
  std::string out = line(head);
  std::vector<std::string> rule;
  for (std::size_t c = 0; c < head.size(); ++c) rule.push_back(std::string(w[c], '-'));
  out += line(rule);
  for (const MetricRow& r : rows) {
    out += line({r.metric, r.source, r.goal, r.labmm, met_text(r.met)});
  }
  return out;
}

nlohmann::json rows_json(const std::vector<MetricRow>& rows) {
  nlohmann::json out = nlohmann::json::array();
  for (const MetricRow& r : rows) {
    out.push_back({{"key", r.key},
                   {"metric", r.metric},
                   {"source", r.source},
                   {"goal", r.goal},
                   {"labmm", r.labmm},
                   {"met", r.met ? nlohmann::json(*r.met) : nlohmann::json(nullptr)}});
  }
  return out;
}

std::string format_report_md(const CampaignSummary& s, const ReportContext& ctx) {
  std::string md = "# " + ctx.title + "\n\n";
  for (const std::string& d : ctx.details) md += "- " + d + "\n";
  md += "- trials: " + std::to_string(s.trials) + " (" + std::to_string(s.completed_trials) +
        " completed, " + std::to_string(s.failed_trials) + " failed to run)\n";
  md += "- grasp success: " + std::to_string(s.grasp_successes) + " of " +
        std::to_string(s.grasp_trials) + " trials with the object, Wilson 95 % interval [" +
        fixed(100.0 * s.grasp_success_ci95_low, 2) + " %, " +
        fixed(100.0 * s.grasp_success_ci95_high, 2) + " %]\n";
  md += "- object absent: " + std::to_string(s.absent_correct) + " of " +
        std::to_string(s.absent_trials) + " trials reported not found with no false positive; " +
        std::to_string(s.true_negatives) + " true negatives, " + std::to_string(s.false_positives) +
        " false positives, " + std::to_string(s.partial_frames) +
        " partly visible frames (not scored)\n";
  md += "- frames processed: " + std::to_string(s.frames) + "; tracking frames " +
        std::to_string(s.tracking_frames) + "; simulated time " + fixed(s.sim_time_s_total, 1) +
        " s; mean trial wall time " + fixed(s.trial_wall_time_s_mean, 2) + " s\n";
  // What a batch job's memory limit (sbatch --mem) must cover: the campaign plus J such children.
  md += "- peak memory per trial (the child's resident set): max " +
        with_unit(s.trial_peak_rss_mb_max, 0, "MiB") + ", p95 " +
        with_unit(s.trial_peak_rss_mb_p95, 0, "MiB") + "\n\n";
  md += "## The source's table\n\n" + format_table(metric_rows(s)) + "\n";
  md += "Further figures: pose error p50 " + with_unit(s.pose_error_mm_p50, 2, "mm") + ", p95 " +
        with_unit(s.pose_error_mm_p95, 2, "mm") + ", max " +
        with_unit(s.pose_error_mm_max, 2, "mm") + "; latency p99 " +
        with_unit(s.detection_latency_ms_p99, 2, "ms") + ".\n\n";
  md += "## Outcomes\n\n| outcome | trials |\n|---|---|\n";
  for (const auto& [name, n] : s.outcomes) {
    md.append("| ").append(name).append(" | ").append(std::to_string(n)).append(" |\n");
  }
  if (!s.failed_trial_indices.empty()) {
    md += "\nTrials whose child failed (reasons in trials.jsonl):";
    for (std::uint64_t i : s.failed_trial_indices) md.append(" ").append(std::to_string(i));
    md += "\n";
  }
  md +=
      "\n## Plots\n\n![pose error](pose_error.png)\n\n![latency](latency.png)\n\n"
      "![outcomes](outcomes.png)\n";
  return md;
}

}  // namespace labmm::firmware::campaign
