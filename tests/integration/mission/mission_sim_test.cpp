// The whole mission in the simulation (SimCell + MissionSystem + VirtualExecutive), through
// `labmm sim`'s in-process trial runner: the default scene must succeed (lifted ≥ 5 cm, held
// 2 s, gripper reporting the object) with sub-millimetre pose error; with --cases N > 1 the
// next N−1 randomised trials (sample_trial, seeds 2..N) run too and their success rate is
// reported and bounded (a soak: `mission_sim_test --cases 20`).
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

TEST(MissionSim, RandomisedTrialsMostlySucceed) {
  const std::uint64_t n = labmm::test::case_count(1);
  if (n < 2) GTEST_SKIP() << "randomised trials run with --cases N > 1";
  int ok = 0;
  for (std::uint64_t s = 2; s <= n; ++s) {
    const nlohmann::json j = trial(s, true);
    std::fprintf(stderr, "seed %llu: %s\n", static_cast<unsigned long long>(s),
                 j["outcome"].get<std::string>().c_str());
    ok += j["grasp_success"].get<bool>() ? 1 : 0;
  }
  const double rate = static_cast<double>(ok) / static_cast<double>(n - 1);
  std::fprintf(stderr, "success rate %.3f over %llu randomised trials\n", rate,
               static_cast<unsigned long long>(n - 1));
  EXPECT_GE(rate, 0.8);
}
