#pragma once
// `labmm campaign`: runs the trial set (or one shard of it) as child processes, J at a time:
// by default forked copies of the campaign itself that run the trial in-process (the fork
// server: what `labmm sim --randomize --json --seed <trial seed>` runs, without exec'ing it);
// appends each result to DIR/trials.jsonl as it ends; then writes summary.json, report.md and the
// plots, and prints the source's table. `--merge` joins several directories' trials.jsonl into one
// summary.
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "campaign/trial_set.hpp"

namespace labmm::firmware::campaign {

// Bad input: the message names the argument; exit code 2.
struct CampaignInputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct CampaignOptions {
  std::uint64_t trials = 0;
  std::uint64_t seed = 0;
  std::size_t jobs = 1;
  std::string out_dir;
  Shard shard;
  std::string scenario;  // a scenario file, or empty for the embedded default
  std::optional<double> duration_s;
  double trial_timeout_s = 600.0;
  // argv prefix of a child (the sub-command and its options are appended). Empty: this binary.
  std::vector<std::string> child_command;
  // With no child_command: fork the campaign and run the trial in the child (true), or exec
  // this binary's `sim` for every trial (false: a fresh process each, the reference).
  bool fork_server = true;
  bool json = false;
};

// Returns the process exit code (0 done, 1 failed or interrupted, 2 bad input). Throws
// CampaignInputError for bad input found before any trial starts.
int run_campaign(const CampaignOptions& options);

struct MergeOptions {
  std::vector<std::string> dirs;
  std::string out_dir;
  std::optional<std::uint64_t> expected_trials;  // --trials: report the indices still missing
  bool json = false;
};

int merge_campaigns(const MergeOptions& options);

// The child's full argv for one trial.
std::vector<std::string> child_argv(const CampaignOptions& options, std::uint64_t trial_seed);

}  // namespace labmm::firmware::campaign
