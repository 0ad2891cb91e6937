// `labmm campaign` with its real child, `labmm sim --randomize --json --seed <trial seed>`: a
// two-trial campaign completes, every record holds a §3 document for its own trial seed, and
// the summary's figures meet bounds a regression would break (both trials grasped, tracking,
// precision and recall near 1, sub-millimetre pose error; none null). Slow:
// each trial is a whole simulated mission (about 4 s of CPU), so CI runs two. And a campaign of
// the fork server interrupted by SIGINT leaves no child behind and resumes.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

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
  // Campaign seed 3 draws the object in both trials (by design of the test: its trials are
  // possible scenes with the book present), so every figure has data: a null is a failure. The
  // bounds are the labmm goals (docs/campaign.md) or looser; the figures measured were 1.0, 1.0,
  // 1.0, 1.0 and a 0.23 mm mean error, so a regression in perception, tracking or grasping
  // breaks them, and a broken scorer that reports no frames does too.
  for (const char* k :
       {"tracking_accuracy", "grasp_success_rate", "precision", "recall", "pose_error_mm_mean",
        "pose_error_mm_p95", "detection_latency_ms_p50", "perception_fps"}) {
    ASSERT_TRUE(s[k].is_number()) << k << " is " << s[k].dump();
  }
  EXPECT_EQ(s["grasp_trials"], 2);
  EXPECT_EQ(s["absent_trials"], 0);
  EXPECT_EQ(s["outcomes"]["success"], 2) << s["outcomes"].dump();
  EXPECT_EQ(s["grasp_success_rate"].get<double>(), 1.0);
  EXPECT_GE(s["tracking_accuracy"].get<double>(), 0.95);
  EXPECT_GE(s["tracking_frames"].get<int>(), 50);
  EXPECT_GE(s["precision"].get<double>(), 0.99);
  EXPECT_GE(s["recall"].get<double>(), 0.95);
  EXPECT_GE(s["detection_counts"]["true_positives"].get<int>(), 300);
  EXPECT_LE(s["pose_error_mm_mean"].get<double>(), 1.0);
  EXPECT_LE(s["pose_error_mm_p95"].get<double>(), 1.5);
  // Loose: a latency on a shared machine (the goal is 5 ms; 2.5 ms measured).
  EXPECT_LE(s["detection_latency_ms_p50"].get<double>(), 20.0);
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

// Processes whose command line contains `needle` (a forked child keeps the campaign's).
int processes_with(const std::string& needle) {
  int n = 0;
  for (const fs::directory_entry& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::string cmd;
    try {
      cmd = labmm::test::read_text_file(e.path() / "cmdline");
    } catch (const std::exception&) {
      continue;  // it ended while we looked
    }
    if (cmd.find(needle) != std::string::npos) ++n;
  }
  return n;
}

std::vector<std::string> lines_of(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::string> v;
  for (std::string l; std::getline(in, l);) v.push_back(l);
  return v;
}

TEST(CampaignSim, AnInterruptedForkServerCampaignLeavesNoChildAndResumes) {
  const char* bin = std::getenv("LABMM_BIN");
  ASSERT_NE(bin, nullptr);
  char tmpl[] = "/tmp/labmm_campaign_fork_int_XXXXXX";
  ASSERT_NE(::mkdtemp(tmpl), nullptr);
  const fs::path dir = tmpl;
  const std::string out = (dir / "c").string();
  const std::vector<std::string> argv = {bin,      "campaign", "--trials",   "6", "--seed", "5",
                                         "--jobs", "2",        "--duration", "3", "--out",  out};
  const pid_t pid = labmm::test::spawn_process(argv, dir / "out", dir / "err");
  ASSERT_TRUE(
      labmm::test::wait_for_text(dir / "c" / "trials.jsonl", "\n", std::chrono::seconds(240)));
  ::kill(pid, SIGINT);
  const labmm::test::ProcessResult r = labmm::test::finish_process(pid, dir / "out", dir / "err");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("interrupted"), std::string::npos) << r.err;
  EXPECT_EQ(processes_with(out), 0) << "a forked child outlived the campaign";
  const std::vector<std::string> before = lines_of(dir / "c" / "trials.jsonl");
  ASSERT_GE(before.size(), 1u);
  ASSERT_LT(before.size(), 6u);

  const labmm::test::ProcessResult resumed =
      labmm::test::run_process(argv, dir / "out2", dir / "err2");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  const std::vector<std::string> after = lines_of(dir / "c" / "trials.jsonl");
  ASSERT_EQ(after.size(), 6u);
  for (std::size_t i = 0; i < before.size(); ++i) EXPECT_EQ(after[i], before[i]);  // kept
  for (const std::string& l : after) EXPECT_EQ(json::parse(l)["status"], "ok") << l.substr(0, 300);
  fs::remove_all(dir);
}

}  // namespace
