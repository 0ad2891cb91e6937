// `labmm campaign` with its real child, `labmm sim --randomize --json --seed <trial seed>`: a
// two-trial campaign completes, every record holds a §3 document for its own trial seed, and
// the summary carries the figures (fractions in 0..1). Slow:
// each trial is a whole simulated mission (about 40 s of CPU), so CI runs two.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "campaign/trial_set.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

TEST(CampaignSim, ATwoTrialCampaignOfTheRealMissionCompletes) {
  const char* bin = std::getenv("LABMM_BIN");
  ASSERT_NE(bin, nullptr);
  char tmpl[] = "/tmp/labmm_campaign_sim_XXXXXX";
  ASSERT_NE(::mkdtemp(tmpl), nullptr);
  const fs::path dir = tmpl;
  const std::string cmd = std::string(bin) +
                          " campaign --trials 2 --seed 3 --jobs 2 --json --out " +
                          (dir / "c").string() + " 2>" + (dir / "err").string();
  FILE* p = popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  std::string out;
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
  const int status = pclose(p);
  std::ifstream err_in(dir / "err");
  std::stringstream err;
  err << err_in.rdbuf();
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << err.str();
  const json s = json::parse(out);
  EXPECT_EQ(s["trials"], 2);
  EXPECT_EQ(s["failed_trials"], 0) << err.str();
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
