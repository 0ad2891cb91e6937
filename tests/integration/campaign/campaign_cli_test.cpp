// `labmm campaign` end to end with a stand-in child (fake_sim_child): the pool runs every trial
// once, child failures become records with their reason, an interrupted or torn log resumes
// without re-running recorded trials, shards + merge equal the whole run, and bad arguments exit
// 2 naming the argument. The expected figures come from fake_sim_model.hpp, not from the
// campaign's code.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "campaign/trial_set.hpp"
#include "fake_sim_model.hpp"
#include "labmm/test/child_process.hpp"

namespace {

namespace fs = std::filesystem;
using labmm::firmware::campaign::trial_seed;
using nlohmann::json;

using CliResult = labmm::test::ProcessResult;
using labmm::test::read_text_file;

class CampaignCli : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_NE(std::getenv("LABMM_BIN"), nullptr);
    ASSERT_NE(std::getenv("FAKE_CHILD"), nullptr);
    char tmpl[] = "/tmp/labmm_campaign_test_XXXXXX";
    ASSERT_NE(::mkdtemp(tmpl), nullptr);
    dir_ = tmpl;
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Starts labmm with args; stdout and stderr go to files in the temp dir.
  pid_t spawn(const std::vector<std::string>& args) {
    std::vector<std::string> argv = {std::getenv("LABMM_BIN")};
    argv.insert(argv.end(), args.begin(), args.end());
    return labmm::test::spawn_process(argv, dir_ / "stdout", dir_ / "stderr");
  }
  CliResult finish(pid_t pid) {
    return labmm::test::finish_process(pid, dir_ / "stdout", dir_ / "stderr");
  }
  CliResult labmm(const std::vector<std::string>& args) { return finish(spawn(args)); }

  // The campaign's arguments with the fake child and its behaviour options.
  std::vector<std::string> campaign(const std::vector<std::string>& args,
                                    const std::vector<std::string>& child_args = {}) {
    std::vector<std::string> a = {"campaign", "--child-command", std::getenv("FAKE_CHILD")};
    for (const auto& c : child_args) {
      a.push_back("--child-arg=" + c);
    }
    a.insert(a.end(), args.begin(), args.end());
    return a;
  }

  static std::vector<json> lines(const fs::path& p) {
    std::vector<json> out;
    std::istringstream in(read_text_file(p));
    for (std::string l; std::getline(in, l);) out.push_back(json::parse(l));
    return out;
  }

  fs::path dir_;
};

// The figures a campaign over `trials` (the good ones) must report, computed from the model.
struct Expected {
  std::uint64_t trials = 0, failed = 0, successes = 0, tp = 0, fp = 0, fn = 0, tracking = 0,
                tracking_ok = 0;
  std::vector<double> errors, latencies;
};

Expected expected_for(std::uint64_t seed, const std::vector<std::uint64_t>& trials,
                      std::uint64_t hang, std::uint64_t crash, std::uint64_t fail,
                      std::uint64_t garbage) {
  Expected e;
  for (std::uint64_t i : trials) {
    ++e.trials;
    const std::uint64_t s = trial_seed(seed, i);
    if (labmm::test::fake_behaviour(s, hang, crash, fail, garbage) !=
        labmm::test::FakeBehaviour::kAnswer) {
      ++e.failed;
      continue;
    }
    const auto c = labmm::test::fake_counts(s);
    e.successes += c.success;
    e.tp += c.tp;
    e.fp += c.fp;
    e.fn += c.fn;
    e.tracking += c.tracking;
    e.tracking_ok += c.tracking_ok;
    for (std::uint64_t k = 0; k < c.tp; ++k)
      e.errors.push_back(labmm::test::fake_pose_error_mm(s, k));
    for (std::uint64_t k = 0; k < c.frames; ++k)
      e.latencies.push_back(labmm::test::fake_latency_ms(s, k));
  }
  return e;
}

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

std::vector<std::uint64_t> range(std::uint64_t n) {
  std::vector<std::uint64_t> v;
  for (std::uint64_t i = 0; i < n; ++i) v.push_back(i);
  return v;
}

TEST_F(CampaignCli, RunsEveryTrialOnceAndRecordsChildFailuresWithTheirReason) {
  // Moduli chosen so that this seed's 24 trials include every kind of failure (checked below).
  const std::uint64_t seed = 11, n = 24;
  const auto out = dir_ / "c";
  const CliResult r =
      labmm(campaign({"--trials", std::to_string(n), "--seed", std::to_string(seed), "--jobs", "4",
                      "--out", out.string(), "--trial-timeout", "3", "--json"},
                     {"--hang-mod", "23", "--crash-mod", "7", "--fail-mod", "5", "--garbage-mod",
                      "11", "--invocations", (dir_ / "inv").string()}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto recs = lines(out / "trials.jsonl");
  ASSERT_EQ(recs.size(), n);
  std::set<std::uint64_t> seen;
  std::set<std::string> kinds;
  for (const json& rec : recs) {
    const std::uint64_t i = rec["trial"];
    EXPECT_TRUE(seen.insert(i).second) << "trial " << i << " twice";
    const std::uint64_t s = trial_seed(seed, i);
    EXPECT_EQ(rec["trial_seed"].get<std::uint64_t>(), s);
    const auto b = labmm::test::fake_behaviour(s, 23, 7, 5, 11);
    using B = labmm::test::FakeBehaviour;
    if (b == B::kAnswer) {
      EXPECT_EQ(rec["status"], "ok");
      EXPECT_EQ(rec["result"], labmm::test::fake_result(s));
      continue;
    }
    ASSERT_EQ(rec["status"], "failed") << rec.dump();
    const std::string reason = rec["reason"];
    switch (b) {
      case B::kHang:
        EXPECT_EQ(reason.rfind("timed out after 3 s", 0), 0u) << reason;
        kinds.insert("hang");
        break;
      case B::kCrash:
        EXPECT_EQ(reason.rfind("killed by signal 6", 0), 0u) << reason;
        kinds.insert("crash");
        break;
      case B::kFail:
        EXPECT_EQ(reason.rfind("exit code 1", 0), 0u) << reason;
        EXPECT_NE(reason.find("simulated internal error"), std::string::npos) << reason;
        kinds.insert("fail");
        break;
      default:
        EXPECT_EQ(reason.rfind("bad result: stdout is not one JSON object", 0), 0u) << reason;
        kinds.insert("garbage");
    }
  }
  EXPECT_EQ(kinds.size(), 4u) << "the seed no longer exercises every failure kind";
  EXPECT_EQ(lines(dir_ / "inv").size(), n);  // each child ran exactly once

  const Expected e = expected_for(seed, range(n), 23, 7, 5, 11);
  for (const json& s : {json::parse(r.out), json::parse(read_text_file(out / "summary.json"))}) {
    EXPECT_EQ(s["trials"].get<std::uint64_t>(), n);
    EXPECT_EQ(s["failed_trials"].get<std::uint64_t>(), e.failed);
    EXPECT_DOUBLE_EQ(s["grasp_success_rate"].get<double>(),
                     static_cast<double>(e.successes) / static_cast<double>(n));
    EXPECT_DOUBLE_EQ(s["precision"].get<double>(),
                     static_cast<double>(e.tp) / static_cast<double>(e.tp + e.fp));
    EXPECT_DOUBLE_EQ(s["recall"].get<double>(),
                     static_cast<double>(e.tp) / static_cast<double>(e.tp + e.fn));
    EXPECT_DOUBLE_EQ(s["tracking_accuracy"].get<double>(),
                     static_cast<double>(e.tracking_ok) / static_cast<double>(e.tracking));
    EXPECT_NEAR(s["pose_error_mm_mean"].get<double>(), mean(e.errors), 1e-9);
    EXPECT_NEAR(s["perception_fps"].get<double>(), 1000.0 / mean(e.latencies), 1e-6);
    std::vector<double> l = e.latencies;
    std::sort(l.begin(), l.end());
    const double h = 0.5 * static_cast<double>(l.size() - 1);
    const auto lo = static_cast<std::size_t>(h);
    EXPECT_NEAR(s["detection_latency_ms_p50"].get<double>(),
                l[lo] + (h - static_cast<double>(lo)) * (l[lo + 1] - l[lo]), 1e-9);
  }
  const std::string report = read_text_file(out / "report.md");
  EXPECT_NE(report.find("| tracking accuracy"), std::string::npos);
  EXPECT_NE(report.find("98.4 %"), std::string::npos);
  for (const char* png : {"pose_error.png", "latency.png", "outcomes.png"}) {
    const std::string bytes = read_text_file(out / png);
    ASSERT_GT(bytes.size(), 8u) << png;
    EXPECT_EQ(bytes.substr(1, 3), "PNG") << png;
  }
}

TEST_F(CampaignCli, TheTableGoesToStdoutAndProgressToStderr) {
  const CliResult r = labmm(
      campaign({"--trials", "3", "--seed", "1", "--jobs", "2", "--out", (dir_ / "t").string()}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("| metric"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("| grasp success rate"), std::string::npos);
  EXPECT_NE(r.err.find("3/3"), std::string::npos) << r.err;
  EXPECT_EQ(r.out.find("fake sim"), std::string::npos);  // children's stderr is not passed on
}

TEST_F(CampaignCli, ResumeSkipsRecordedTrialsAndRedoesATornLastLine) {
  const auto out = dir_ / "r";
  const auto inv = dir_ / "inv";
  const std::vector<std::string> args = {"--trials", "10", "--seed", "5",
                                         "--jobs",   "3",  "--out",  out.string()};
  ASSERT_EQ(labmm(campaign(args, {"--invocations", inv.string()})).exit_code, 0);
  // Keep 4 whole records and half of the fifth, as a kill during the write would leave it.
  const std::string text = read_text_file(out / "trials.jsonl");
  std::size_t cut = 0;
  for (int k = 0; k < 4; ++k) cut = text.find('\n', cut) + 1;
  const std::size_t fifth_end = text.find('\n', cut);
  const std::string kept = text.substr(0, cut);
  std::ofstream(out / "trials.jsonl", std::ios::trunc | std::ios::binary)
      << kept << text.substr(cut, (fifth_end - cut) / 2);
  fs::remove(inv);

  const CliResult r = labmm(campaign(args, {"--invocations", inv.string()}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("torn"), std::string::npos) << r.err;
  EXPECT_EQ(lines(inv).size(), 6u);  // only the 6 trials not recorded whole ran again
  const std::string after = read_text_file(out / "trials.jsonl");
  EXPECT_EQ(after.substr(0, kept.size()), kept);  // recorded trials are kept byte for byte
  std::set<std::uint64_t> idx;
  for (const json& rec : lines(out / "trials.jsonl")) idx.insert(rec["trial"].get<std::uint64_t>());
  EXPECT_EQ(idx.size(), 10u);

  // A finished campaign run again runs nothing and reports the same figures.
  fs::remove(inv);
  const CliResult again = labmm(campaign(args, {"--invocations", inv.string()}));
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_FALSE(fs::exists(inv));
}

TEST_F(CampaignCli, AnInterruptedCampaignLosesNoFinishedTrialAndResumes) {
  const auto out = dir_ / "i";
  const std::vector<std::string> args = {"--trials", "12", "--seed", "3",
                                         "--jobs",   "2",  "--out",  out.string()};
  std::vector<std::string> json_args = args;
  json_args.push_back("--json");
  const pid_t pid = spawn(campaign(json_args, {"--sleep-ms", "300"}));
  // Interrupt once the first trial is on disk (a loaded machine starts processes slowly).
  labmm::test::wait_for_text(out / "trials.jsonl", "\n", std::chrono::seconds(30));
  ::kill(pid, SIGINT);
  const CliResult r = finish(pid);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("interrupted"), std::string::npos) << r.err;
  const auto recs = lines(out / "trials.jsonl");  // every line whole (parse would throw)
  EXPECT_GE(recs.size(), 1u);
  EXPECT_LT(recs.size(), 12u);
  for (const json& rec : recs) EXPECT_EQ(rec["status"], "ok") << rec.dump();  // none killed
  // The interrupted run still prints its one JSON document and writes summary.json, both of
  // exactly the trials on disk.
  const json printed = json::parse(r.out);
  const json summary = json::parse(read_text_file(out / "summary.json"));
  for (const json& s : {printed, summary}) {
    EXPECT_EQ(s["interrupted"], true);
    EXPECT_EQ(s["trials"].get<std::size_t>(), recs.size());
    EXPECT_EQ(s["trials_not_run"].get<std::size_t>(), 12u - recs.size());
  }
  const CliResult resumed = labmm(campaign(args));
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  const auto all = lines(out / "trials.jsonl");
  EXPECT_EQ(all.size(), 12u);
  std::set<std::uint64_t> indices;
  for (const json& rec : all) indices.insert(rec["trial"].get<std::uint64_t>());
  EXPECT_EQ(indices.size(), 12u);  // nothing run twice
  const json complete = json::parse(read_text_file(out / "summary.json"));
  EXPECT_EQ(complete["interrupted"], false);
  EXPECT_EQ(complete["trials"].get<std::size_t>(), 12u);
}

TEST_F(CampaignCli, ShardsMergedEqualTheWholeCampaign) {
  const std::string n = "9", seed = "21";
  const auto whole = dir_ / "whole";
  ASSERT_EQ(labmm(campaign({"--trials", n, "--seed", seed, "--jobs", "3", "--out", whole.string()},
                           {"--fail-mod", "4"}))
                .exit_code,
            0);
  std::vector<std::string> merge_args = {"campaign", "--merge"};
  for (int i = 0; i < 3; ++i) {
    const auto d = dir_ / ("shard" + std::to_string(i));
    const CliResult r = labmm(campaign({"--trials", n, "--seed", seed, "--jobs", "2", "--shard",
                                        std::to_string(i) + "/3", "--out", d.string()},
                                       {"--fail-mod", "4"}));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    for (const json& rec : lines(d / "trials.jsonl")) {
      EXPECT_EQ(rec["trial"].get<std::uint64_t>() % 3, static_cast<std::uint64_t>(i));
    }
    merge_args.push_back(d.string());
  }
  merge_args.push_back((dir_ / "shard0").string());  // the same trials twice: identical, fine
  merge_args.insert(merge_args.end(), {"--out", (dir_ / "merged").string(), "--trials", n});
  const CliResult m = labmm(merge_args);
  ASSERT_EQ(m.exit_code, 0) << m.err;
  const json a = json::parse(read_text_file(whole / "summary.json"));
  const json b = json::parse(read_text_file(dir_ / "merged" / "summary.json"));
  for (const char* k :
       {"trials", "failed_trials", "grasp_success_rate", "tracking_accuracy", "pose_error_mm_mean",
        "detection_latency_ms_p50", "precision", "recall", "perception_fps", "outcomes"}) {
    EXPECT_EQ(a[k], b[k]) << k;
  }
  EXPECT_EQ(lines(dir_ / "merged" / "trials.jsonl").size(), 9u);

  // A trial with two different results is an error naming the trial.
  auto recs = lines(dir_ / "shard1" / "trials.jsonl");
  std::ofstream conflict_file(dir_ / "conflict.jsonl");
  const fs::path conflict = dir_ / "conflict";
  fs::create_directories(conflict);
  json changed = recs.front();
  changed["status"] = "failed";
  changed.erase("result");
  changed["reason"] = "exit code 1";
  std::ofstream(conflict / "trials.jsonl") << changed.dump() << "\n";
  const CliResult bad = labmm({"campaign", "--merge", (dir_ / "shard1").string(), conflict.string(),
                               "--out", (dir_ / "m2").string()});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("trial " + std::to_string(changed["trial"].get<std::uint64_t>())),
            std::string::npos)
      << bad.err;
  // Asking for more trials than the shards hold: the merge says which are missing and fails.
  const CliResult gaps = labmm({"campaign", "--merge", (dir_ / "shard1").string(), "--out",
                                (dir_ / "m3").string(), "--trials", n, "--json"});
  EXPECT_EQ(gaps.exit_code, 1);
  EXPECT_EQ(json::parse(gaps.out)["missing_trials"].size(), 6u);
}

TEST_F(CampaignCli, BadArgumentsExitTwoNamingTheArgument) {
  const std::string out = (dir_ / "b").string();
  const struct {
    std::vector<std::string> args;
    const char* named;
  } cases[] = {
      {{"--trials", "0", "--seed", "1", "--out", out}, "--trials"},
      {{"--seed", "1", "--out", out}, "--trials"},
      {{"--trials", "3", "--out", out}, "--seed"},
      {{"--trials", "3", "--seed", "1", "--jobs", "0", "--out", out}, "--jobs"},
      {{"--trials", "3", "--seed", "1", "--shard", "3/3", "--out", out}, "--shard"},
      {{"--trials", "3", "--seed", "1", "--shard", "one/3", "--out", out}, "--shard"},
      {{"--trials", "3", "--seed", "1", "--scenario", "/nonexistent.yaml", "--out", out},
       "--scenario"},
      {{"--trials", "3", "--seed", "1", "--trial-timeout", "-1", "--out", out}, "--trial-timeout"},
      {{"--merge", (dir_ / "nothing").string(), "--out", out}, "--merge"},
  };
  for (const auto& c : cases) {
    const CliResult r = labmm(campaign(c.args));
    EXPECT_EQ(r.exit_code, 2) << c.named << ": " << r.err;
    EXPECT_NE(r.err.find(c.named), std::string::npos) << r.err;
  }
  // Resuming into a directory of another campaign.
  ASSERT_EQ(labmm(campaign({"--trials", "2", "--seed", "1", "--out", out})).exit_code, 0);
  CliResult r = labmm(campaign({"--trials", "2", "--seed", "2", "--out", out}));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--out"), std::string::npos) << r.err;
  // A child that refuses its input (exit 2) stops the campaign with its message: the
  // configuration is wrong, not the trial.
  r = labmm(
      campaign({"--trials", "4", "--seed", "1", "--out", (dir_ / "x").string()}, {"--refuse"}));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("scenario.objekt: unknown key"), std::string::npos) << r.err;
}

// A batch scheduler ends a job by signalling all its processes (Slurm's scancel and time limit:
// SIGTERM to each): a child that dies of SIGTERM it did not get from the campaign was
// interrupted, not a failed trial. The campaign stops as interrupted, records nothing for it,
// and the resumed run gives every trial its real result.
TEST_F(CampaignCli, AChildEndedBySigtermFromOutsideIsNotAFailedTrial) {
  const auto out = dir_ / "term";
  const std::vector<std::string> args = {"--trials", "6", "--seed", "3",
                                         "--jobs",   "1", "--out",  out.string()};
  const CliResult r = labmm(campaign(args, {"--term-mod", "1"}));
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("interrupted"), std::string::npos) << r.err;
  const std::string log =
      fs::exists(out / "trials.jsonl") ? read_text_file(out / "trials.jsonl") : "";
  EXPECT_EQ(log, "") << "a trial ended by the job's SIGTERM was recorded";
  const CliResult resumed = labmm(campaign(args));
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  const auto recs = lines(out / "trials.jsonl");
  EXPECT_EQ(recs.size(), 6u);
  for (const json& rec : recs) EXPECT_EQ(rec["status"], "ok") << rec.dump();
}

}  // namespace
