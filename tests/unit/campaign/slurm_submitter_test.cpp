// `labmm campaign submit` without a cluster: MaxArraySize read from scontrol's output, shards
// chunked with an index offset so no index reaches the cap, the generated task script run under
// bash with a task id (it must name the right shard), sbatch's refusal of a chunk reported with
// the chunk and sbatch's message, and a second submission sending only the unfinished shards
// (and cancelling the merge that can no longer run). The Slurm tools are a fake CommandRunner
// with canned outputs that records every call.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "campaign/campaign_runner.hpp"
#include "campaign/slurm_submitter.hpp"
#include "campaign/trial_log.hpp"
#include "campaign/trial_set.hpp"
#include "labmm/drivers/linux/process_runner.hpp"

namespace {

using namespace labmm::firmware::campaign;
using labmm::drivers::linux::ProcessOutput;
namespace fs = std::filesystem;
using nlohmann::json;

// A scontrol show config excerpt as Slurm 22.05 prints it.
std::string scontrol_config(std::uint64_t max_array_size) {
  return "Configuration data as of 2026-12-25T12:33:04\n"
         "AccountingStorageBackupHost = (null)\n"
         "MaxArraySize            = " +
         std::to_string(max_array_size) +
         "\n"
         "MaxJobCount             = 10000\n"
         "MaxStepCount            = 40000\n";
}

ProcessOutput answer(int code, std::string out, std::string err = "") {
  ProcessOutput p;
  p.started = true;
  p.exited = true;
  p.exit_code = code;
  p.out = std::move(out);
  p.err = std::move(err);
  return p;
}

// The fake Slurm: answers from the members, records each argv.
struct FakeSlurm {
  std::uint64_t max_array_size = 1001;
  int next_job = 100;
  int refuse_call = -1;    // the n-th sbatch call (0-based) fails
  std::string squeue_out;  // what squeue prints
  std::vector<std::vector<std::string>> calls;
  int sbatch_calls = 0;

  CommandRunner runner() {
    return [this](const std::vector<std::string>& argv) {
      calls.push_back(argv);
      if (argv[0] == "scontrol") return answer(0, scontrol_config(max_array_size));
      if (argv[0] == "squeue") return answer(0, squeue_out);
      if (argv[0] == "scancel") return answer(0, "");
      if (argv[0] == "sbatch") {
        if (sbatch_calls++ == refuse_call) {
          return answer(1, "",
                        "sbatch: error: Batch job submission failed: Invalid job array "
                        "specification\n");
        }
        return answer(0, std::to_string(next_job++) + "\n");
      }
      return answer(127, "", "unexpected command");
    };
  }
  std::vector<std::vector<std::string>> of(const std::string& tool) const {
    std::vector<std::vector<std::string>> out;
    for (const auto& c : calls) {
      if (c[0] == tool) out.push_back(c);
    }
    return out;
  }
};

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The `--array=` line of a script.
std::string array_line(const std::string& script) {
  const std::string key = "#SBATCH --array=";
  const auto at = script.find(key);
  if (at == std::string::npos) return "";
  return script.substr(at + key.size(), script.find('\n', at) - at - key.size());
}

class SlurmSubmitter : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/labmm_slurm_submitter_XXXXXX";
    ASSERT_NE(::mkdtemp(tmpl), nullptr);
    dir_ = tmpl;
    o_.trials = 20;
    o_.seed = 5;
    o_.shards = 5;
    o_.out_dir = (dir_ / "camp").string();
    o_.labmm = "/usr/bin/labmm";
    o_.cpus_per_task = 2;
    o_.time_limit = "00:10:00";
    o_.mem = "2G";
    o_.max_running = 2;
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Every trial of `shard` recorded (as a failed child: failures count as done), or all but one.
  void record_shard(std::uint64_t shard, bool complete) {
    std::vector<TrialRecord> records;
    for (std::uint64_t i : shard_trials(o_.trials, Shard{shard, o_.shards})) {
      TrialRecord r;
      r.trial = i;
      r.campaign_seed = o_.seed;
      r.trial_seed = trial_seed(o_.seed, i);
      r.scenario = "default";
      r.reason = "exit code 1";
      records.push_back(r);
    }
    if (!complete) records.pop_back();
    fs::create_directories(shard_dir(o_, shard));
    write_trial_log(shard_dir(o_, shard) + "/trials.jsonl", records);
  }

  fs::path dir_;
  SlurmOptions o_;
};

TEST(SlurmText, MaxArraySizeFromScontrol) {
  EXPECT_EQ(parse_max_array_size(scontrol_config(1001)), 1001u);
  EXPECT_EQ(parse_max_array_size("MaxArraySize=4\n"), 4u);
  EXPECT_THROW(parse_max_array_size("MaxJobCount = 10000\n"), std::runtime_error);
  EXPECT_THROW(parse_max_array_size("MaxArraySize = many\n"), std::runtime_error);
}

TEST(SlurmText, ArraySpecAndJobId) {
  EXPECT_EQ(array_spec({0, 1, 2, 5, 7, 8}, 4), "0-2,5,7-8%4");
  EXPECT_EQ(array_spec({3}, 0), "3");
  EXPECT_EQ(parse_job_id("1234\n"), "1234");
  EXPECT_EQ(parse_job_id("1234;cluster\n"), "1234");
  EXPECT_EQ(parse_job_id("Submitted batch job 12\n"), std::nullopt);
}

// The cap is on the index: 2500 shards with MaxArraySize 1001 are three chunks whose indices stay
// within 0..1000 and whose offset + index gives back every shard exactly once.
TEST(SlurmText, ChunksKeepEveryIndexBelowTheCap) {
  std::vector<std::uint64_t> all(2500);
  for (std::uint64_t i = 0; i < all.size(); ++i) all[i] = i;
  const auto chunks = plan_chunks(all, 1001);
  ASSERT_EQ(chunks.size(), 3u);
  std::vector<std::uint64_t> back;
  for (const ArrayChunk& c : chunks) {
    EXPECT_EQ(c.offset % 1001, 0u);
    for (std::uint64_t i : c.indices) {
      EXPECT_LT(i, 1001u);
      back.push_back(c.offset + i);
    }
  }
  EXPECT_EQ(back, all);
  EXPECT_EQ(array_spec(chunks[2].indices, 0), "0-497");
  // A resubmission's scattered shards: only the chunks that hold one.
  const auto some = plan_chunks({5, 1000, 1001, 2499}, 1001);
  ASSERT_EQ(some.size(), 3u);
  EXPECT_EQ(array_spec(some[0].indices, 0), "5,1000");
  EXPECT_EQ(some[1].offset, 1001u);
  EXPECT_EQ(array_spec(some[1].indices, 0), "0");
  EXPECT_EQ(array_spec(some[2].indices, 0), "497");
  EXPECT_THROW(plan_chunks({0}, 0), std::runtime_error);
}

// The task script, run by bash with /bin/echo as labmm: task 3 of the chunk at offset 1001 is
// shard 1004, into its own folder, with every campaign option passed on.
TEST_F(SlurmSubmitter, TaskScriptRunsTheShardOfItsIndex) {
  o_.shards = 2500;
  o_.trials = 5000;
  o_.labmm = "/bin/echo";
  o_.out_dir = (dir_ / "it's here").string();  // a quote survives bash
  o_.duration_s = 1.5;
  o_.child_command = {"/x/fake child", "--sleep-ms", "50"};
  const std::string script = task_script(o_, ArrayChunk{1001, {0, 1, 2, 3}}, 1);
  EXPECT_EQ(array_line(script), "0-3%2");
  EXPECT_NE(script.find("#SBATCH --cpus-per-task=2\n"), std::string::npos);
  EXPECT_NE(script.find("#SBATCH --time=00:10:00\n"), std::string::npos);
  EXPECT_NE(script.find("#SBATCH --mem=2G\n"), std::string::npos);
  const fs::path path = dir_ / "task.sh";
  std::ofstream(path) << script;
  const auto run = labmm::drivers::linux::run_process(
      {"env", "SLURM_ARRAY_TASK_ID=3", "bash", path.string()}, 20.0);
  ASSERT_TRUE(run.ok()) << run.describe();
  EXPECT_NE(run.out.find("shard 1004 of 2500"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("campaign --trials 5000 --seed 5 --jobs 2 --shard 1004/2500 --out " +
                         o_.out_dir +
                         "/shards/1004 --duration 1.5 --trial-timeout 600 "
                         "--child-command /x/fake child --child-arg=--sleep-ms --child-arg=50\n"),
            std::string::npos)
      << run.out;
}

// The merge script joins all K shard folders into OUT and asks for the whole trial count.
TEST_F(SlurmSubmitter, MergeScriptNamesEveryShard) {
  o_.labmm = "/bin/echo";
  const fs::path path = dir_ / "merge.sh";
  std::ofstream(path) << merge_script(o_);
  const auto run = labmm::drivers::linux::run_process({"bash", path.string()}, 20.0);
  ASSERT_TRUE(run.ok()) << run.describe();
  std::string dirs;
  for (int k = 0; k < 5; ++k) dirs += " " + o_.out_dir + "/shards/" + std::to_string(k);
  EXPECT_EQ(run.out, "campaign --merge" + dirs + " --trials 20 --out " + o_.out_dir + "\n");
}

// 5 shards with MaxArraySize 2: three array jobs (0-1, 2-3 as offset 2, 4 as offset 4), then the
// merge after all three.
TEST_F(SlurmSubmitter, SubmitsChunksThenADependentMerge) {
  FakeSlurm slurm;
  slurm.max_array_size = 2;
  ASSERT_EQ(submit_campaign(o_, slurm.runner()), 0);
  const auto sb = slurm.of("sbatch");
  ASSERT_EQ(sb.size(), 4u);
  const fs::path s = fs::path(o_.out_dir) / "slurm";
  EXPECT_EQ(sb[0], (std::vector<std::string>{"sbatch", "--parsable", (s / "array-0.sbatch")}));
  EXPECT_EQ(array_line(read(s / "array-0.sbatch")), "0-1%2");
  EXPECT_EQ(array_line(read(s / "array-1.sbatch")), "0-1%2");
  EXPECT_NE(read(s / "array-1.sbatch").find("shard=$((SLURM_ARRAY_TASK_ID + 2))"),
            std::string::npos);
  EXPECT_EQ(array_line(read(s / "array-2.sbatch")), "0%2");
  EXPECT_EQ(sb[3],
            (std::vector<std::string>{"sbatch", "--parsable", "--dependency=afterok:100:101:102",
                                      (s / "merge.sbatch").string()}));
  const json jobs = json::parse(read(s / "jobs.json"));
  EXPECT_EQ(jobs["array_jobs"], json({"100", "101", "102"}));
  EXPECT_EQ(jobs["merge_job"], "103");
  EXPECT_TRUE(slurm.of("squeue").empty());  // nothing submitted before
}

// sbatch refuses the second chunk: exit 1, the chunk and sbatch's words on stderr, no merge.
TEST_F(SlurmSubmitter, RefusedChunkFailsLoudly) {
  FakeSlurm slurm;
  slurm.max_array_size = 2;
  slurm.refuse_call = 1;
  ::testing::internal::CaptureStderr();
  const int rc = submit_campaign(o_, slurm.runner());
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(rc, 1);
  EXPECT_NE(err.find("chunk 1 (shards 2 + [0-1%2]"), std::string::npos) << err;
  EXPECT_NE(err.find("Invalid job array specification"), std::string::npos) << err;
  EXPECT_EQ(slurm.of("sbatch").size(), 2u);  // no third chunk, no merge
}

// The second submission: shard 1 lacks a trial and shard 3 has none; the others are complete.
// Only 1 and 3 are submitted, and the old merge (pending, its dependency failed) is cancelled.
TEST_F(SlurmSubmitter, ResubmitsOnlyUnfinishedShards) {
  FakeSlurm first;
  ASSERT_EQ(submit_campaign(o_, first.runner()), 0);
  record_shard(0, true);
  record_shard(1, false);
  record_shard(2, true);
  record_shard(4, true);
  EXPECT_EQ(unfinished_shards(o_), (std::vector<std::uint64_t>{1, 3}));

  FakeSlurm again;
  again.next_job = 200;
  again.squeue_out = "101 PENDING\n";  // the merge job of the first submission
  ::testing::internal::CaptureStderr();
  ASSERT_EQ(submit_campaign(o_, again.runner()), 0);
  ::testing::internal::GetCapturedStderr();
  ASSERT_EQ(again.of("squeue").size(), 1u);
  EXPECT_EQ(again.of("squeue")[0].back(), "--jobs=100,101");
  EXPECT_EQ(again.of("scancel"), (std::vector<std::vector<std::string>>{{"scancel", "101"}}));
  const fs::path s = fs::path(o_.out_dir) / "slurm";
  EXPECT_EQ(array_line(read(s / "array-0.sbatch")), "1,3%2");
  EXPECT_EQ(again.of("sbatch").back()[2], "--dependency=afterok:200");

  // Array jobs of the last submission still queued: refused, nothing submitted.
  FakeSlurm busy;
  busy.squeue_out = "200 RUNNING\n";
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(submit_campaign(o_, busy.runner()), 1);
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("200 (RUNNING)"), std::string::npos) << err;
  EXPECT_TRUE(busy.of("sbatch").empty());
}

// Every shard done but no merged summary: only the merge, without a dependency.
TEST_F(SlurmSubmitter, FinishedShardsGetOnlyAMerge) {
  for (std::uint64_t k = 0; k < o_.shards; ++k) record_shard(k, true);
  FakeSlurm slurm;
  ASSERT_EQ(submit_campaign(o_, slurm.runner()), 0);
  const auto sb = slurm.of("sbatch");
  ASSERT_EQ(sb.size(), 1u);
  EXPECT_EQ(sb[0].size(), 3u) << "no --dependency";
}

// Another campaign (seed) in the same --out is bad input naming --out.
TEST_F(SlurmSubmitter, AnotherCampaignInTheSameOutIsRefused) {
  FakeSlurm slurm;
  ASSERT_EQ(submit_campaign(o_, slurm.runner()), 0);
  o_.seed = 6;
  try {
    submit_campaign(o_, slurm.runner());
    FAIL() << "accepted another campaign";
  } catch (const CampaignInputError& e) {
    EXPECT_NE(std::string(e.what()).find("--out"), std::string::npos) << e.what();
  }
  o_.seed = 5;
  o_.shards = 30;
  EXPECT_THROW(submit_campaign(o_, slurm.runner()), CampaignInputError);  // more shards than trials
}

// The primitive the Slurm tools run through: both streams, the exit code, a timeout that kills,
// a program that is not there.
TEST(RunProcess, ReportsOutputExitCodeTimeoutAndMissingPrograms) {
  using labmm::drivers::linux::run_process;
  const auto r = run_process({"sh", "-c", "echo out; echo err >&2; exit 3"}, 20.0);
  EXPECT_TRUE(r.started && r.exited) << r.describe();
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_EQ(r.out, "out\n");
  EXPECT_EQ(r.err, "err\n");
  EXPECT_EQ(r.describe(), "exit code 3: err");
  const auto slow = run_process({"sleep", "30"}, 0.3);
  EXPECT_TRUE(slow.timed_out);
  EXPECT_FALSE(slow.ok());
  EXPECT_EQ(slow.signal, 9);
  const auto none = run_process({"/nonexistent/sbatch"}, 5.0);
  EXPECT_FALSE(none.started);
  EXPECT_NE(none.describe().find("/nonexistent/sbatch"), std::string::npos) << none.describe();
}

}  // namespace
