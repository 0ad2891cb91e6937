// `labmm campaign submit`: the campaign as a Slurm job array of shards plus a dependent merge
// job (campaign/slurm_submitter.hpp; docs/campaign.md "On a Slurm cluster"). A sub-command of
// `campaign` rather than a `--slurm` flag: its options (partition, time, memory, array cap) mean
// nothing to a local run and a local run's (--shard, --merge, --jobs) nothing to it, so neither
// option set has to refuse the other's.
#include <algorithm>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "campaign/campaign_runner.hpp"
#include "campaign/slurm_submitter.hpp"
#include "commands/commands.hpp"
#include "commands/option_checks.hpp"
#include "labmm/drivers/linux/process_runner.hpp"

namespace labmm::firmware {

namespace {

namespace fs = std::filesystem;

std::string absolute(const std::string& path) {
  std::error_code ec;
  const fs::path p = fs::absolute(path, ec);
  return ec ? path : p.lexically_normal().string();
}

std::string this_binary() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? "labmm" : p.string();
}

// Digit groups separated by `sep`: how many, or 0 if a group is empty or not all digits.
int digit_groups(const std::string& text, char sep) {
  int groups = 0;
  std::size_t start = 0;
  while (true) {
    const std::size_t end = std::min(text.find(sep, start), text.size());
    if (end == start) return 0;
    for (std::size_t i = start; i < end; ++i) {
      if (text[i] < '0' || text[i] > '9') return 0;
    }
    ++groups;
    if (end == text.size()) return groups;
    start = end + 1;
  }
}

// sbatch --time: minutes, MM:SS, HH:MM:SS, D-HH, D-HH:MM or D-HH:MM:SS.
bool slurm_time(const std::string& t) {
  const std::size_t dash = t.find('-');
  if (dash == std::string::npos) {
    const int n = digit_groups(t, ':');
    return n >= 1 && n <= 3;
  }
  const int days = digit_groups(t.substr(0, dash), ':');
  const int rest = digit_groups(t.substr(dash + 1), ':');
  return days == 1 && rest >= 1 && rest <= 3;
}

// sbatch --mem: a number with an optional K, M, G or T suffix.
bool slurm_mem(const std::string& m) {
  const bool suffix = !m.empty() && std::string("KMGT").find(m.back()) != std::string::npos;
  return digit_groups(suffix ? m.substr(0, m.size() - 1) : m, ':') == 1;
}

// An integer option's lower bound, with a message that says so (CLI11 prefixes the option name).
CLI::Validator at_least(long long min) {
  return CLI::Validator(
      [min](std::string& text) -> std::string {
        try {
          std::size_t used = 0;
          const long long v = std::stoll(text, &used);
          if (used == text.size() && v >= min) return "";
        } catch (const std::exception&) {
        }
        return "must be an integer >= " + std::to_string(min) + ", not '" + text + "'";
      },
      "INT>=" + std::to_string(min));
}

}  // namespace

void add_campaign_submit_command(CLI::App& campaign, int& exit_code) {
  auto* cmd = campaign.add_subcommand(
      "submit", "Submit the campaign to Slurm: an sbatch array of shards plus a merge job");
  struct Options {
    std::uint64_t trials = 0;
    std::uint64_t seed = 0;
    std::uint64_t shards = 0;
    std::string out;
    std::string scenario;
    double duration_s = 0.0;
    double trial_timeout_s = 600.0;
    std::uint64_t cpus_per_task = 1;
    std::string partition;
    std::string time_limit;
    std::string mem;
    std::uint64_t max_running = 0;
    std::string job_name;
    std::string labmm;
    std::string child_command;
    std::vector<std::string> child_args;
    bool json = false;
  };
  auto opt = std::make_shared<Options>();
  // The numbers as `labmm campaign` checks them (-1 refused, not wrapped; NaN refused).
  auto* trials = cmd->add_option("--trials", opt->trials, "Number of trials in the campaign")
                     ->check(option_checks::whole_in(1, 1'000'000));
  auto* seed = cmd->add_option("--seed", opt->seed, "Campaign seed S (trial i: see docs)")
                   ->check(option_checks::whole_in(0, UINT64_MAX));
  auto* shards = cmd->add_option("--shards", opt->shards, "Number of shards (array tasks) K")
                     ->check(option_checks::whole_in(1, 1'000'000));
  cmd->add_option("--out", opt->out,
                  "Campaign directory: shards/<I>/ per task, slurm/ scripts and logs, the merged "
                  "summary (default campaign-<seed>)");
  cmd->add_option("--scenario", opt->scenario, "Scenario file passed to every trial");
  cmd->add_option("--duration", opt->duration_s, "Simulated seconds per trial (labmm sim's)")
      ->check(at_least(1));
  cmd->add_option("--trial-timeout", opt->trial_timeout_s,
                  "Wall seconds before a trial's child is killed (recorded as failed)")
      ->check(option_checks::finite_above(0.0, 604800.0))
      ->capture_default_str();
  cmd->add_option("--cpus-per-task", opt->cpus_per_task,
                  "CPUs of each task (sbatch --cpus-per-task), also its --jobs")
      ->check(at_least(1))
      ->capture_default_str();
  cmd->add_option("--partition", opt->partition, "sbatch --partition (default: the cluster's)");
  cmd->add_option("--time", opt->time_limit, "sbatch --time per task, e.g. 02:00:00");
  cmd->add_option("--mem", opt->mem,
                  "sbatch --mem per task, e.g. 4G (summary.json's trial_peak_rss_mb_max helps)");
  cmd->add_option("--max-running", opt->max_running,
                  "At most N tasks of an array at once (sbatch --array=...%N)")
      ->check(at_least(1));
  cmd->add_option("--job-name", opt->job_name, "sbatch --job-name (default labmm-<seed>)");
  cmd->add_option("--labmm", opt->labmm,
                  "The labmm binary the tasks run, as the nodes see it (default: this one)");
  // Hidden (empty group): tests pass the stand-in child on to the tasks.
  cmd->add_option("--child-command", opt->child_command, "Child executable instead of labmm")
      ->group("");
  cmd->add_option("--child-arg", opt->child_args, "Argument before the child's sub-command")
      ->group("");
  cmd->add_flag("--json", opt->json, "One JSON document on stdout");
  cmd->callback([opt, &exit_code, trials, seed, shards] {
    try {
      if (trials->count() == 0) throw campaign::CampaignInputError("--trials: required");
      if (seed->count() == 0) throw campaign::CampaignInputError("--seed: required");
      if (shards->count() == 0) throw campaign::CampaignInputError("--shards: required");
      if (!opt->time_limit.empty() && !slurm_time(opt->time_limit)) {
        throw campaign::CampaignInputError("--time: '" + opt->time_limit +
                                           "' is not a Slurm time (minutes, HH:MM:SS, D-HH:MM)");
      }
      if (!opt->mem.empty() && !slurm_mem(opt->mem)) {
        throw campaign::CampaignInputError("--mem: '" + opt->mem +
                                           "' is not a Slurm size (a number, optional K/M/G/T)");
      }
      if (!opt->scenario.empty() && !fs::is_regular_file(opt->scenario)) {
        throw campaign::CampaignInputError("--scenario: cannot read '" + opt->scenario + "'");
      }
      campaign::SlurmOptions o;
      o.trials = opt->trials;
      o.seed = opt->seed;
      o.shards = opt->shards;
      o.out_dir = absolute(opt->out.empty() ? "campaign-" + std::to_string(o.seed) : opt->out);
      if (!opt->scenario.empty()) o.scenario = absolute(opt->scenario);
      if (opt->duration_s > 0.0) o.duration_s = opt->duration_s;
      o.trial_timeout_s = opt->trial_timeout_s;
      if (!opt->child_command.empty()) {
        o.child_command.push_back(absolute(opt->child_command));
        o.child_command.insert(o.child_command.end(), opt->child_args.begin(),
                               opt->child_args.end());
      }
      o.labmm = opt->labmm.empty() ? this_binary() : absolute(opt->labmm);
      o.cpus_per_task = opt->cpus_per_task;
      o.partition = opt->partition;
      o.time_limit = opt->time_limit;
      o.mem = opt->mem;
      o.max_running = opt->max_running;
      o.job_name = opt->job_name;
      o.json = opt->json;
      exit_code = campaign::submit_campaign(o, [](const std::vector<std::string>& argv) {
        return drivers::linux::run_process(argv, 120.0);
      });
    } catch (const campaign::CampaignInputError& e) {
      std::fprintf(stderr, "labmm campaign submit: %s\n", e.what());
      if (opt->json) {
        std::printf("%s\n", nlohmann::json({{"ok", false},
                                            {"error", {{"kind", "input"}, {"message", e.what()}}}})
                                .dump()
                                .c_str());
      }
      exit_code = 2;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "labmm campaign submit: %s\n", e.what());
      if (opt->json) {
        std::printf("%s\n",
                    nlohmann::json(
                        {{"ok", false}, {"error", {{"kind", "internal"}, {"message", e.what()}}}})
                        .dump()
                        .c_str());
      }
      exit_code = 1;
    }
  });
}

}  // namespace labmm::firmware
