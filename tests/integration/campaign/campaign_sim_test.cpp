// `labmm campaign` with its real child, `labmm sim --randomize --json --seed <trial seed>`: a
// two-trial campaign completes, every record holds a §3 document for its own trial seed, and
// the summary carries the figures (fractions in 0..1). Slow:
// each trial is a whole simulated mission (about 40 s of CPU), so CI runs two.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "campaign/trial_set.hpp"
#include "labmm/test/child_process.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

TEST(CampaignSim, ATwoTrialCampaignOfTheRealMissionCompletes) {
  const char* bin = std::getenv("LABMM_BIN");
  ASSERT_NE(bin, nullptr);
  char tmpl[] = "/tmp/labmm_campaign_sim_XXXXXX";
  ASSERT_NE(::mkdtemp(tmpl), nullptr);
  const fs::path dir = tmpl;
  const labmm::test::ProcessResult run =
      labmm::test::run_process({bin, "campaign", "--trials", "2", "--seed", "3", "--jobs", "2",
                                "--json", "--out", (dir / "c").string()},
                               dir / "out", dir / "err");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::string& out = run.out;
  const json s = json::parse(out);
  EXPECT_EQ(s["trials"], 2);
  EXPECT_EQ(s["failed_trials"], 0) << run.err;
  EXPECT_EQ(s["session"]["children"], "fork") << run.err;  // the fork server ran them
  for (const char* k : {"tracking_accuracy", "grasp_success_rate", "precision", "recall"}) {
    if (s[k].is_null()) continue;  // no frames of that kind in two trials
    EXPECT_GE(s[k].get<double>(), 0.0) << k;
    EXPECT_LE(s[k].get<double>(), 1.0) << k;
  }
  EXPECT_GT(s["perception_fps"].get<double>(), 0.0);
  std::ifstream log(dir / "c" / "trials.jsonl");
  int lines = 0;
  for (std::string l; std::getline(log, l); ++lines) {
    const json r = json::parse(l);
    ASSERT_EQ(r["status"], "ok") << l.substr(0, 400);
    EXPECT_EQ(r["result"]["seed"].get<std::uint64_t>(),
              labmm::firmware::campaign::trial_seed(3, r["trial"].get<std::uint64_t>()));
    EXPECT_EQ(r["result"]["hash"].get<std::string>().size(), 16u);
  }
  EXPECT_EQ(lines, 2);
  fs::remove_all(dir);
}

}  // namespace
