// The whole mission in the simulation (SimCell + MissionSystem + VirtualExecutive), through
// `labmm sim`'s in-process trial runner: the default scene must succeed (lifted ≥ 5 cm, held
// 2 s, gripper reporting the object) with sub-millimetre pose error; and the next N−1 randomised
// trials (sample_trial, seeds 2..N; CI's N is 31) run too, their success rate reported and
// bounded (a soak: `mission_sim_test --cases 200`).
#include <gtest/gtest.h>

#include <cstdio>
#include <numeric>

#include "labmm/test/test_options.hpp"
#include "mission/sim_trial.hpp"

namespace ms = labmm::firmware::mission;

namespace {

nlohmann::json trial(std::uint64_t seed, bool randomize) {
  ms::SimTrialOptions o;
  o.seed = seed;
  o.seed_given = true;
  o.randomize = randomize;
  o.duration_s = 40.0;
  bool bad = false;
  return ms::run_sim_trial(o, bad, nullptr);
}

double mean(const std::vector<double>& v) {
  return v.empty() ? 0.0 : std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

}  // namespace

TEST(MissionSim, DefaultSceneIsGraspedLiftedAndHeld) {
  const nlohmann::json j = trial(1, false);
  std::fprintf(stderr, "default scene: %s in %.1f s simulated, %.1f s wall\n",
               j["outcome"].get<std::string>().c_str(), j["sim_time_s"].get<double>(),
               j["wall_time_s"].get<double>());
  EXPECT_EQ(j["outcome"], "success");
  EXPECT_TRUE(j["grasp_success"].get<bool>());
  EXPECT_GE(j["lift_m"].get<double>(), 0.05);
  EXPECT_GE(j["held_s"].get<double>(), 2.0);
  const auto& p = j["perception"];
  EXPECT_GT(p["true_positives"].get<int>(), 50);
  EXPECT_EQ(p["tracking_ok_frames"], p["tracking_frames"]);
  EXPECT_LT(mean(p["pose_error_mm"].get<std::vector<double>>()), 1.0);
  EXPECT_EQ(j["hash"].get<std::string>().size(), 16U);
  // Every state change is an event with a reason, the first one the start.
  ASSERT_GE(j["events"].size(), 10U);
  EXPECT_EQ(j["events"][0]["reason"], "start");
  EXPECT_EQ(j["events"].back()["state"], "succeeded");
}

TEST(MissionSim, TrialOnceDrawnIntoTheBalanceIsRedrawnAndSucceeds) {
  // Campaign seed 1, trial 19: sample_trial put the book 33 mm inside the balance, and the
  // solver ejected it from the fingers at the lift (lost_object, dropped). It is redrawn now.
  const nlohmann::json j = trial(12999811736474759027ULL, true);
  std::fprintf(stderr, "redrawn trial: %s after %d redraws, %.1f s simulated\n",
               j["outcome"].get<std::string>().c_str(), j["trial_redraws"].get<int>(),
               j["sim_time_s"].get<double>());
  EXPECT_GE(j["trial_redraws"].get<int>(), 1);
  EXPECT_TRUE(j["object_present"].get<bool>());
  EXPECT_EQ(j["outcome"], "success");
  EXPECT_TRUE(j["grasp_success"].get<bool>());
}

TEST(MissionSim, AbsentObjectIsReportedNotFoundWithoutFalsePositives) {
  // Campaign seed 1, trial 5 has no book at the workstation (one trial in ten).
  const nlohmann::json j = trial(16247700015443706586ULL, true);
  EXPECT_FALSE(j["object_present"].get<bool>());
  EXPECT_EQ(j["outcome"], "lost_object");
  EXPECT_EQ(j["events"].back()["reason"], "lost_timeout");
  EXPECT_FALSE(j["grasp_success"].get<bool>());
  const auto& p = j["perception"];
  EXPECT_GT(p["true_negatives"].get<int>(), 90);  // 4 s of search at 30 Hz, and the drive
  EXPECT_EQ(p["false_positives"].get<int>(), 0);
  EXPECT_EQ(p["true_positives"].get<int>(), 0);
  EXPECT_LT(j["sim_time_s"].get<double>(), 8.0);
}

// The bound: with --cases N (CI: 31, so 30 randomised trials, about 27 with the object) at most
// one trial with the object may fail (rate ≥ 0.96). The 1000-trial campaigns grasped 899 of 899
// (Wilson 95 % lower bound 99.57 %, docs/campaign.md), so on these fixed seeds a correct build
// grasps them all; a regression to the source project's 96.7 % would fail about one trial in 30
// and one to 90 % about three: the bound catches the second surely and the first often. An
// absent object must be reported lost, never grasped. Fewer than 20 trials with the object is
// too few for the rate to mean anything, and fails.
TEST(MissionSim, RandomisedTrialsMostlySucceed) {
  const std::uint64_t n = labmm::test::case_count(31);
  if (n < 2) GTEST_SKIP() << "randomised trials run with --cases N > 1";
  int ok = 0;
  std::uint64_t absent = 0;
  for (std::uint64_t s = 2; s <= n; ++s) {
    const nlohmann::json j = trial(s, true);
    std::fprintf(stderr, "seed %llu: %s\n", static_cast<unsigned long long>(s),
                 j["outcome"].get<std::string>().c_str());
    if (!j["object_present"].get<bool>()) {
      ++absent;
      EXPECT_EQ(j["outcome"], "lost_object") << "seed " << s;
      EXPECT_FALSE(j["grasp_success"].get<bool>()) << "seed " << s;
      EXPECT_EQ(j["perception"]["false_positives"].get<int>(), 0) << "seed " << s;
      continue;
    }
    ok += j["grasp_success"].get<bool>() ? 1 : 0;
  }
  const std::uint64_t with_object = n - 1 - absent;
  const double rate = static_cast<double>(ok) / static_cast<double>(with_object);
  std::fprintf(
      stderr, "success rate %.3f over %llu randomised trials with the object (%llu absent)\n", rate,
      static_cast<unsigned long long>(with_object), static_cast<unsigned long long>(absent));
  if (n >= 31) {
    EXPECT_GE(with_object, 20U) << "too few trials with the object for a rate";
  }
  EXPECT_GE(rate, 0.96);
}
