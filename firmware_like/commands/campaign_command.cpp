// `labmm campaign`: N randomised trials of the simulated mission, J child processes at a time
// (forked copies of the campaign running `labmm sim --randomize --json --seed <trial seed>`'s
// trial in-process; `--exec-children` execs that command instead), resumable, shardable, mergeable;
// the source's table at the end. docs/campaign.md describes the files and the batch-scheduler use.
#include <unistd.h>

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "campaign/campaign_runner.hpp"
#include "commands/commands.hpp"
#include "commands/json_error.hpp"
#include "commands/option_checks.hpp"

namespace labmm::firmware {

namespace {

// A million trials of about 40 CPU-seconds each is 11,000 CPU-hours: beyond any campaign, and the
// trial list (8 bytes a trial) stays small.
constexpr std::uint64_t kMaxTrials = 1'000'000;
constexpr std::uint64_t kMaxJobs = 1024;
constexpr double kMaxTrialTimeoutS = 604800.0;  // a week

}  // namespace

void add_campaign_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand(
      "campaign", "Run N randomised simulated trials in parallel and summarise them");
  add_campaign_submit_command(*cmd, exit_code);
  struct Options {
    std::uint64_t trials = 0;
    std::uint64_t seed = 0;
    std::size_t jobs = 0;
    std::string out;
    std::string shard = "0/1";
    std::string scenario;
    double duration_s = 0.0;
    double trial_timeout_s = 600.0;
    std::vector<std::string> merge;
    std::string child_command;
    std::vector<std::string> child_args;
    bool exec_children = false;
    bool json = false;
  };
  auto opt = std::make_shared<Options>();
  namespace oc = option_checks;
  auto* trials = cmd->add_option("--trials", opt->trials, "Number of trials in the campaign")
                     ->check(oc::whole_in(1, kMaxTrials));
  auto* seed = cmd->add_option("--seed", opt->seed, "Campaign seed S (trial i: see docs)")
                   ->check(oc::whole_in(0, UINT64_MAX));
  auto* jobs =
      cmd->add_option("--jobs", opt->jobs, "Child processes at once (default: online CPUs)")
          ->check(oc::whole_in(1, kMaxJobs));
  cmd->add_option("--out", opt->out,
                  "Output directory (default campaign-<seed>[-shard-I-of-N], or merged)");
  cmd->add_option("--shard", opt->shard, "Run only slice I of N (0 <= I < N): trials i = I mod N")
      ->capture_default_str();
  cmd->add_option("--scenario", opt->scenario, "Scenario file passed to every trial");
  cmd->add_option("--duration", opt->duration_s, "Simulated seconds per trial (labmm sim's)")
      ->check(oc::finite_above(0.0, oc::kMaxSimDurationS));
  cmd->add_option("--trial-timeout", opt->trial_timeout_s,
                  "Wall seconds before a trial's child is killed (recorded as failed)")
      ->check(oc::finite_above(0.0, kMaxTrialTimeoutS))
      ->capture_default_str();
  auto* merge = cmd->add_option("--merge", opt->merge,
                                "Join the trials.jsonl of these directories into one summary")
                    ->expected(1, -1);
  // Hidden (empty group): tests replace the child with a stand-in that prints the §3 document.
  cmd->add_option("--child-command", opt->child_command, "Child executable instead of this one")
      ->group("");
  cmd->add_option("--child-arg", opt->child_args, "Argument before the child's sub-command")
      ->group("");
  cmd->add_flag("--exec-children", opt->exec_children,
                "Exec `labmm sim` for every trial instead of forking the campaign (the reference)")
      ->group("");
  cmd->add_flag("--json", opt->json, "One JSON document on stdout instead of the table");
  merge->excludes("--shard")->excludes("--scenario")->excludes("--duration")->excludes("--jobs");
  cmd->callback([opt, &exit_code, trials, seed, merge, jobs, cmd] {
    if (cmd->got_subcommand("submit")) return;  // `campaign submit` did the work
    try {
      if (merge->count() > 0) {
        if (seed->count() > 0) throw campaign::CampaignInputError("--seed: not used with --merge");
        campaign::MergeOptions m;
        m.dirs = opt->merge;
        m.out_dir = opt->out.empty() ? "campaign-merged" : opt->out;
        if (trials->count() > 0) m.expected_trials = opt->trials;
        m.json = opt->json;
        exit_code = campaign::merge_campaigns(m);
        return;
      }
      if (trials->count() == 0) throw campaign::CampaignInputError("--trials: required");
      if (seed->count() == 0) throw campaign::CampaignInputError("--seed: required");
      campaign::CampaignOptions c;
      c.trials = opt->trials;
      c.seed = opt->seed;
      if (jobs->count() > 0 && opt->jobs == 0) {
        throw campaign::CampaignInputError("--jobs: must be at least 1");
      }
      const long cpus = ::sysconf(_SC_NPROCESSORS_ONLN);
      c.jobs = opt->jobs > 0 ? opt->jobs : static_cast<std::size_t>(cpus > 0 ? cpus : 1);
      std::string error;
      const auto shard = campaign::parse_shard(opt->shard, error);
      if (!shard) throw campaign::CampaignInputError("--shard: " + error);
      c.shard = *shard;
      c.out_dir = opt->out;
      if (c.out_dir.empty()) {
        c.out_dir = "campaign-" + std::to_string(c.seed);
        if (!c.shard.whole()) {
          c.out_dir +=
              "-shard-" + std::to_string(c.shard.index) + "-of-" + std::to_string(c.shard.count);
        }
      }
      c.scenario = opt->scenario;
      if (opt->duration_s > 0.0) c.duration_s = opt->duration_s;
      c.trial_timeout_s = opt->trial_timeout_s;
      if (!opt->child_command.empty()) {
        c.child_command.push_back(opt->child_command);
        c.child_command.insert(c.child_command.end(), opt->child_args.begin(),
                               opt->child_args.end());
      }
      c.fork_server = !opt->exec_children;
      c.json = opt->json;
      exit_code = campaign::run_campaign(c);
    } catch (const campaign::CampaignInputError& e) {
      std::fprintf(stderr, "labmm campaign: %s\n", e.what());
      if (opt->json) print_json_error("bad_input", e.what());
      exit_code = 2;
    }
  });
}

}  // namespace labmm::firmware
