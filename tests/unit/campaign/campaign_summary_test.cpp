// The summary's statistics against values worked out by hand (and numpy / the Wilson formula
// for the percentiles and the interval).
#include <gtest/gtest.h>

#include <cmath>

#include "campaign/campaign_report.hpp"
#include "campaign/campaign_summary.hpp"
#include "campaign/trial_set.hpp"

namespace {

using namespace labmm::firmware::campaign;

TrialRecord record(std::uint64_t i, const std::string& perception, bool success) {
  TrialRecord r;
  r.trial = i;
  r.campaign_seed = 1;
  r.trial_seed = trial_seed(1, i);
  r.scenario = "default";
  r.ok = true;
  r.wall_time_s = 2.0;
  std::string err;
  const std::string doc = R"({"hash":"0000000000000001","seed":)" + std::to_string(r.trial_seed) +
                          R"(,"outcome":")" + (success ? "success" : "lost_object") +
                          R"(","grasp_success":)" + (success ? "true" : "false") +
                          R"(,"sim_time_s":10.0,"perception":)" + perception + "}";
  auto parsed = parse_sim_result(doc, r.trial_seed, err);
  EXPECT_TRUE(parsed) << err;
  r.result = parsed ? *parsed : nlohmann::json();
  return r;
}

TEST(CampaignSummary, PercentileIsLinearBetweenOrderStatistics) {
  // numpy.percentile([1, 2, 3, 4], 50) = 2.5; ([1, 2, 3, 4, 10], 90) = 7.6.
  EXPECT_DOUBLE_EQ(percentile({4, 1, 3, 2}, 0.5), 2.5);
  EXPECT_NEAR(percentile({1, 2, 3, 4, 10}, 0.9), 7.6, 1e-12);
  EXPECT_DOUBLE_EQ(percentile({5}, 0.99), 5.0);
  EXPECT_TRUE(std::isnan(percentile({}, 0.5)));
}

TEST(CampaignSummary, WilsonIntervalMatchesTheFormula) {
  // 95 of 100: [0.8882, 0.9785] (Wilson, z = 1.96); 10 of 10: [0.7225, 1].
  auto [lo, hi] = wilson_interval(95, 100);
  EXPECT_NEAR(lo, 0.8882, 1e-4);
  EXPECT_NEAR(hi, 0.9785, 1e-4);
  std::tie(lo, hi) = wilson_interval(10, 10);
  EXPECT_NEAR(lo, 0.7225, 1e-4);
  EXPECT_DOUBLE_EQ(hi, 1.0);
}

TEST(CampaignSummary, PoolsCountsOverTrialsAndCountsFailedChildrenAsFailures) {
  std::vector<TrialRecord> recs;
  recs.push_back(record(0,
                        R"({"frames":10,"true_positives":7,"false_positives":1,)"
                        R"("false_negatives":1,"true_negatives":1,"tracking_frames":6,)"
                        R"("tracking_ok_frames":6,"pose_error_mm":[1,2,3,4,5,6,7],)"
                        R"("latency_ms":[1,1,1,1,1,2,2,2,2,2]})",
                        true));
  recs.push_back(record(1,
                        R"({"frames":4,"true_positives":2,"false_positives":0,)"
                        R"("false_negatives":2,"true_negatives":0,"tracking_frames":4,)"
                        R"("tracking_ok_frames":3,"pose_error_mm":[0.5,0.5],)"
                        R"("latency_ms":[4,4,4,4]})",
                        false));
  TrialRecord failed;
  failed.trial = 2;
  failed.reason = "exit code 1";
  recs.push_back(failed);
  const CampaignSummary s = summarise(recs);
  EXPECT_EQ(s.trials, 3u);
  EXPECT_EQ(s.failed_trials, 1u);
  EXPECT_DOUBLE_EQ(*s.grasp_success_rate, 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(*s.precision, 9.0 / 10.0);  // TP 9, FP 1
  EXPECT_DOUBLE_EQ(*s.recall, 9.0 / 12.0);     // TP 9, FN 3
  EXPECT_DOUBLE_EQ(*s.tracking_accuracy, 9.0 / 10.0);
  EXPECT_DOUBLE_EQ(*s.pose_error_mm_mean, 29.0 / 9.0);  // (28 + 1) / 9 frames
  EXPECT_DOUBLE_EQ(*s.detection_latency_ms_p50, 2.0);   // 5×1, 5×2, 4×4: median of 14 is 2
  EXPECT_DOUBLE_EQ(*s.perception_fps, 1000.0 / (31.0 / 14.0));
  EXPECT_EQ(s.outcomes.at("success"), 1u);
  EXPECT_EQ(s.outcomes.at("lost_object"), 1u);
  EXPECT_EQ(s.outcomes.at("failed"), 1u);
  ASSERT_EQ(s.failed_trial_indices.size(), 1u);
  EXPECT_EQ(s.failed_trial_indices[0], 2u);

  const auto rows = metric_rows(s);
  ASSERT_EQ(rows.size(), 7u);
  EXPECT_EQ(rows[1].key, "grasp_success_rate");
  EXPECT_EQ(rows[1].labmm, "33.33 %");
  EXPECT_FALSE(*rows[1].met);
  EXPECT_EQ(rows[3].labmm, "2.00 ms");
  EXPECT_TRUE(*rows[3].met);  // p50 2 ms <= 5 ms
  const nlohmann::json j = s.to_json();
  for (const char* k :
       {"tracking_accuracy", "grasp_success_rate", "pose_error_mm_mean", "detection_latency_ms_p50",
        "precision", "recall", "perception_fps", "trials"}) {
    EXPECT_TRUE(j.contains(k)) << k;
  }
}

TEST(CampaignSummary, NoDataGivesNullsNotZeros) {
  TrialRecord failed;
  failed.reason = "timed out";
  const CampaignSummary s = summarise({failed});
  EXPECT_DOUBLE_EQ(*s.grasp_success_rate, 0.0);
  EXPECT_FALSE(s.precision);
  EXPECT_FALSE(s.detection_latency_ms_p50);
  EXPECT_TRUE(s.to_json()["precision"].is_null());
  EXPECT_NE(format_table(metric_rows(s)).find("n/a"), std::string::npos);
}

}  // namespace

TEST(CampaignSummary, AbsentTrialsScoreNegativesNotGrasps) {
  // Two trials with the book (one grasped), two without it: one reported not found cleanly,
  // one "found" something (a false positive). The grasp rate is 1 of the 2 with the book.
  const std::string clean = R"({"frames":4,"true_positives":4,"false_positives":0,)"
                            R"("false_negatives":0,"true_negatives":0,"tracking_frames":2,)"
                            R"("tracking_ok_frames":2,"pose_error_mm":[1,1,1,1],)"
                            R"("latency_ms":[1,1,1,1]})";
  std::vector<TrialRecord> recs{record(0, clean, true), record(1, clean, false)};
  TrialRecord a = record(2,
                         R"({"frames":5,"true_positives":0,"false_positives":0,)"
                         R"("false_negatives":0,"true_negatives":5,"partial_frames":0,)"
                         R"("tracking_frames":0,"tracking_ok_frames":0,"pose_error_mm":[],)"
                         R"("latency_ms":[3,3,3,3,3]})",
                         false);
  a.result["object_present"] = false;
  TrialRecord b = a;
  b.trial = 3;
  b.result["perception"]["false_positives"] = 1;
  b.result["perception"]["true_negatives"] = 4;
  b.result["perception"]["partial_frames"] = 2;
  recs.push_back(a);
  recs.push_back(b);
  const CampaignSummary s = summarise(recs);
  EXPECT_EQ(s.trials, 4U);
  EXPECT_EQ(s.grasp_trials, 2U);
  EXPECT_EQ(s.grasp_successes, 1U);
  ASSERT_TRUE(s.grasp_success_rate);
  EXPECT_DOUBLE_EQ(*s.grasp_success_rate, 0.5);
  EXPECT_EQ(s.absent_trials, 2U);
  EXPECT_EQ(s.absent_correct, 1U);
  EXPECT_EQ(s.true_negatives, 9U);
  EXPECT_EQ(s.partial_frames, 2U);
  ASSERT_TRUE(s.precision);
  EXPECT_DOUBLE_EQ(*s.precision, 8.0 / 9.0);
  EXPECT_EQ(s.to_json()["absent_correct"], 1U);
}
