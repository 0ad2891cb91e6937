// A trial run by the campaign's fork server (a forked copy of the warmed-up campaign running
// the trial in-process) gives the same §3 document, run hash included, as the same trial run by
// `labmm sim --randomize --json --seed T` in a fresh process. Everything is compared except the
// wall-clock fields (wall_time_s, the per-frame latencies). Short trials (--duration) reach
// detection and tracking, so the template features, the FLANN index and the tracker are in the
// hash; the whole-mission hashes are compared by the 60-trial campaign in docs/campaign.md.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "campaign/trial_set.hpp"
#include "labmm/test/child_process.hpp"
#include "labmm/test/test_options.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr std::uint64_t kCampaignSeed = 11;
constexpr const char* kDuration = "4";

json without_wall_time(json doc) {
  doc.erase("wall_time_s");
  doc["perception"].erase("latency_ms");
  return doc;
}

TEST(ForkServer, ForkedTrialsEqualFreshProcesses) {
  const char* bin = std::getenv("LABMM_BIN");
  ASSERT_NE(bin, nullptr);
  const std::uint64_t trials = labmm::test::case_count(3);
  char tmpl[] = "/tmp/labmm_fork_sameness_XXXXXX";
  ASSERT_NE(::mkdtemp(tmpl), nullptr);
  const fs::path dir = tmpl;

  const labmm::test::ProcessResult campaign = labmm::test::run_process(
      {bin, "campaign", "--trials", std::to_string(trials), "--seed", std::to_string(kCampaignSeed),
       "--jobs", "2", "--duration", kDuration, "--json", "--out", (dir / "c").string()},
      dir / "out", dir / "err");
  ASSERT_EQ(campaign.exit_code, 0) << campaign.err;
  const json summary = json::parse(campaign.out);
  EXPECT_EQ(summary["session"]["children"], "fork") << campaign.err;
  EXPECT_EQ(summary["failed_trials"], 0) << campaign.err;

  std::map<std::uint64_t, json> forked;
  std::ifstream log(dir / "c" / "trials.jsonl");
  for (std::string line; std::getline(log, line);) {
    const json r = json::parse(line);
    ASSERT_EQ(r["status"], "ok") << line.substr(0, 400);
    forked[r["trial"].get<std::uint64_t>()] = r["result"];
  }
  ASSERT_EQ(forked.size(), trials);

  for (std::uint64_t i = 0; i < trials; ++i) {
    const std::uint64_t seed = labmm::firmware::campaign::trial_seed(kCampaignSeed, i);
    const labmm::test::ProcessResult sim =
        labmm::test::run_process({bin, "sim", "--randomize", "--json", "--seed",
                                  std::to_string(seed), "--duration", kDuration},
                                 dir / "sim_out", dir / "sim_err");
    ASSERT_EQ(sim.exit_code, 0) << sim.err;
    const json fresh = json::parse(sim.out);
    EXPECT_EQ(forked[i]["hash"], fresh["hash"]) << "trial " << i << " seed " << seed;
    // Frames were processed, so the hash covers perception (not only the base driving).
    EXPECT_GT(fresh["perception"]["frames"].get<std::uint64_t>(), 0u) << "trial " << i;
    EXPECT_EQ(without_wall_time(forked[i]), without_wall_time(fresh)) << "trial " << i;
  }
  fs::remove_all(dir);
}

}  // namespace
