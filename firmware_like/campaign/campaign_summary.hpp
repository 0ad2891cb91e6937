#pragma once
// The campaign's figures, computed from the trial records (the only input, so a run, a resume
// and a merge of shards give the same summary for the same records). Definitions:
// - grasp_success_rate: trials with grasp_success / the trials with the object present (a
//   record without "object_present" has it), failed children counted as such failures (an
//   infrastructure failure is not evidence of success); Wilson 95 % interval.
// - absent trials (no object at the workstation, one in ten of a randomised campaign): correct
//   when the mission ends "lost_object" (not found) with no false positive; their frames are
//   the true negatives precision is measured against.
// - tracking_accuracy: Σ tracking_ok_frames / Σ tracking_frames over completed trials.
// - precision, recall: from the pooled detection counts, TP/(TP+FP) and TP/(TP+FN).
// - pose_error_mm_mean, _p50, _p95: over every true-positive frame of every trial.
// - detection_latency_ms_p50, _p99: over every processed frame; perception_fps = 1000 / mean.
// A figure with no data (no frames at all) is absent (JSON null, "n/a" in the table).
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "campaign/trial_record.hpp"

namespace labmm::firmware::campaign {

struct CampaignSummary {
  std::uint64_t trials = 0;
  std::uint64_t completed_trials = 0;
  std::uint64_t failed_trials = 0;
  std::uint64_t grasp_successes = 0;
  std::uint64_t grasp_trials = 0;  // the denominator: object present, or the child failed
  std::uint64_t absent_trials = 0;
  std::uint64_t absent_correct = 0;
  std::map<std::string, std::uint64_t> outcomes;  // "failed" for trials whose child failed

  std::optional<double> grasp_success_rate;
  double grasp_success_ci95_low = 0.0;
  double grasp_success_ci95_high = 1.0;
  std::optional<double> tracking_accuracy;
  std::optional<double> precision;
  std::optional<double> recall;
  std::optional<double> pose_error_mm_mean, pose_error_mm_p50, pose_error_mm_p95, pose_error_mm_max;
  std::optional<double> detection_latency_ms_p50, detection_latency_ms_p99;
  std::optional<double> perception_fps;

  std::uint64_t frames = 0, true_positives = 0, false_positives = 0, false_negatives = 0,
                true_negatives = 0, partial_frames = 0, tracking_frames = 0, tracking_ok_frames = 0;
  double sim_time_s_total = 0.0;
  double trial_wall_time_s_mean = 0.0;
  // Peak resident set of the trials' children (MiB; the records that have it), for choosing a
  // batch job's memory limit. Measured, like the wall times: it varies between runs.
  std::optional<double> trial_peak_rss_mb_max, trial_peak_rss_mb_p95;
  std::vector<std::uint64_t> failed_trial_indices;

  // The pooled samples (for the plots) and the per-trial outcomes in trial order.
  std::vector<double> pose_errors_mm;
  std::vector<double> latencies_ms;
  std::vector<std::pair<std::uint64_t, std::string>> trial_outcomes;

  nlohmann::json to_json() const;
};

CampaignSummary summarise(const std::vector<TrialRecord>& records);

// Linear interpolation between order statistics (Hyndman-Fan type 7, numpy's default).
double percentile(std::vector<double> values, double p);
// Wilson score interval for k successes in n trials (z = 1.96).
std::pair<double, double> wilson_interval(std::uint64_t k, std::uint64_t n);

}  // namespace labmm::firmware::campaign
