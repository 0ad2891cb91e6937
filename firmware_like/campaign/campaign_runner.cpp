#include "campaign/campaign_runner.hpp"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include <nlohmann/json.hpp>

#include "campaign/campaign_plots.hpp"
#include "campaign/campaign_report.hpp"
#include "campaign/campaign_summary.hpp"
#include "campaign/child_pool.hpp"
#include "campaign/progress_bar.hpp"
#include "campaign/trial_log.hpp"
#include "campaign/trial_record.hpp"
#include "config/scenario_file.hpp"
#include "mission/sim_trial.hpp"

namespace labmm::firmware::campaign {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

volatile sig_atomic_t g_interrupted = 0;
void on_interrupt(int) {
  g_interrupted = 1;
}

// SIGINT/SIGTERM set a flag (no SA_RESTART, so poll() returns) for the lifetime of a run.
class InterruptGuard {
 public:
  InterruptGuard() {
    g_interrupted = 0;
    struct sigaction sa {};
    sa.sa_handler = on_interrupt;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~InterruptGuard() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;

 private:
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

std::string self_exe() {
  char buf[PATH_MAX];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) return "/proc/self/exe";
  return std::string(buf, static_cast<std::size_t>(n));
}

std::string one_line(std::string s) {
  std::replace(s.begin(), s.end(), '\n', ' ');
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

void make_dir(const std::string& dir, const char* argument) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) {
    throw CampaignInputError(std::string(argument) + ": cannot create directory '" + dir +
                             "': " + ec.message());
  }
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  if (!out) throw std::runtime_error(path + ": cannot be written");
}

// summary.json, report.md, plots; the table (or the JSON) on stdout.
void write_outputs(const std::string& dir, const std::vector<TrialRecord>& records,
                   const ReportContext& context, json identity, bool as_json) {
  const CampaignSummary summary = summarise(records);
  json s = summary.to_json();
  for (auto& [k, v] : identity.items()) s[k] = v;
  write_text(dir + "/summary.json", s.dump(2) + "\n");
  write_text(dir + "/report.md", format_report_md(summary, context));
  if (!write_campaign_plots(dir, summary)) {
    std::fprintf(stderr, "labmm campaign: warning: a plot could not be written in %s\n",
                 dir.c_str());
  }
  const auto rows = metric_rows(summary);
  if (as_json) {
    s["table"] = rows_json(rows);
    s["out_dir"] = dir;
    std::printf("%s\n", s.dump().c_str());
  } else {
    std::printf("%s", format_table(rows).c_str());
    std::printf(
        "%llu trials (%llu failed to run; %llu without the object, %llu of them reported not "
        "found); grasp success Wilson 95 %% [%.2f %%, %.2f %%]; report: %s/report.md\n",
        static_cast<unsigned long long>(summary.trials),
        static_cast<unsigned long long>(summary.failed_trials),
        static_cast<unsigned long long>(summary.absent_trials),
        static_cast<unsigned long long>(summary.absent_correct),
        100.0 * summary.grasp_success_ci95_low, 100.0 * summary.grasp_success_ci95_high,
        dir.c_str());
  }
  std::fflush(stdout);
}

// Adds `r` to `by_index`, rejecting a different result for a trial already there.
void add_unique(std::map<std::uint64_t, TrialRecord>& by_index, TrialRecord r,
                const std::string& where, std::map<std::uint64_t, std::string>& origin) {
  const auto it = by_index.find(r.trial);
  if (it == by_index.end()) {
    origin[r.trial] = where;
    by_index.emplace(r.trial, std::move(r));
    return;
  }
  if (!it->second.same_trial_result(r)) {
    throw CampaignInputError("--merge: trial " + std::to_string(r.trial) +
                             " has different results in " + origin[r.trial] + " and " + where);
  }
}

// A child ended by SIGTERM, SIGINT or SIGHUP that the campaign did not send (its own kills are
// the timeout's SIGKILL and terminate_all's, whose results are dropped): a batch scheduler ending
// the whole job (scancel, a time limit, pre-emption signal every process of it) or a terminal's
// Ctrl-C on the group. That interrupts the campaign; it says nothing about the trial.
bool ended_from_outside(const ChildResult& c) {
  return c.spawned && !c.exited && !c.timed_out &&
         (c.signal == SIGTERM || c.signal == SIGINT || c.signal == SIGHUP);
}

// What child_argv() asks `labmm sim` to run, for the fork server's in-process trial.
mission::SimTrialOptions trial_options(const CampaignOptions& o, std::uint64_t seed) {
  mission::SimTrialOptions t;
  t.scenario = o.scenario;
  t.seed = seed;
  t.seed_given = true;
  t.duration_s = o.duration_s.value_or(0.0);
  t.randomize = true;
  t.json = true;
  return t;
}

// The fork server's parent, before its first fork: warm the caches every trial reads, then make
// sure it is still single-threaded (a forked child has only the forking thread; a lock held by
// another thread at that moment would stay locked in the child forever). False: exec instead.
bool prepare_fork_server(const CampaignOptions& o, std::uint64_t first_trial) {
  try {
    mission::warm_sim_trial(trial_options(o, trial_seed(o.seed, first_trial)));
  } catch (const std::exception& e) {
    // A bad scenario: the first child says so (and exits 2) exactly as an exec'd one would.
    std::fprintf(stderr, "labmm campaign: no warm-up (%s)\n", one_line(e.what()).c_str());
  }
  const std::size_t threads = process_thread_count();
  if (threads == 1) return true;
  std::fprintf(stderr,
               "labmm campaign: %zu threads in the campaign process; every trial is exec'd "
               "instead of forked\n",
               threads);
  return false;
}

}  // namespace

std::vector<std::string> child_argv(const CampaignOptions& o, std::uint64_t seed) {
  std::vector<std::string> argv = o.child_command;
  if (argv.empty()) argv.push_back(self_exe());
  argv.insert(argv.end(), {"sim", "--randomize", "--json", "--seed", std::to_string(seed)});
  if (!o.scenario.empty()) argv.insert(argv.end(), {"--scenario", o.scenario});
  if (o.duration_s) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", *o.duration_s);
    argv.insert(argv.end(), {"--duration", buf});
  }
  return argv;
}

int run_campaign(const CampaignOptions& o) {
  if (o.trials == 0) throw CampaignInputError("--trials: must be at least 1");
  if (o.jobs == 0) throw CampaignInputError("--jobs: must be at least 1");
  if (!o.scenario.empty()) {
    // Checked whole here (keys, ranges, textures): a scenario every trial would refuse is one
    // error now, not a campaign of failed trials.
    try {
      config::load_scenario(o.scenario);
    } catch (const config::ConfigError& e) {
      throw CampaignInputError(e.what());
    }
  }
  if (!o.child_command.empty() && ::access(o.child_command.front().c_str(), X_OK) != 0) {
    throw CampaignInputError("--child-command: '" + o.child_command.front() +
                             "' is not an executable");
  }
  make_dir(o.out_dir, "--out");
  const std::string scenario_name = o.scenario.empty() ? "default" : o.scenario;
  const std::string log_path = o.out_dir + "/trials.jsonl";

  std::unique_ptr<TrialLog> log;
  try {
    log = std::make_unique<TrialLog>(log_path);
  } catch (const TrialLogError& e) {
    throw CampaignInputError(std::string("--out: ") + e.what());
  }
  if (log->contents().torn_tail) {
    std::fprintf(stderr, "labmm campaign: %s: ignored a torn last line (that trial runs again)\n",
                 log_path.c_str());
  }
  std::map<std::uint64_t, TrialRecord> done;
  std::map<std::uint64_t, std::string> origin;
  for (const TrialRecord& r : log->contents().records) {
    if (r.campaign_seed != o.seed || r.scenario != scenario_name ||
        r.trial_seed != trial_seed(r.campaign_seed, r.trial)) {
      throw CampaignInputError("--out: " + log_path + " holds trial " + std::to_string(r.trial) +
                               " of another campaign (seed " + std::to_string(r.campaign_seed) +
                               ", scenario " + r.scenario + "); use another --out");
    }
    add_unique(done, r, log_path, origin);
  }

  const std::vector<std::uint64_t> wanted = shard_trials(o.trials, o.shard);
  std::vector<std::uint64_t> todo;
  for (std::uint64_t i : wanted) {
    if (!done.count(i)) todo.push_back(i);
  }
  const std::uint64_t already = wanted.size() - todo.size();
  std::fprintf(stderr,
               "labmm campaign: seed %llu, %llu trials%s, %zu to run (%llu already in %s), "
               "%zu jobs\n",
               static_cast<unsigned long long>(o.seed), static_cast<unsigned long long>(o.trials),
               o.shard.whole() ? "" : (", shard " + o.shard.to_string()).c_str(), todo.size(),
               static_cast<unsigned long long>(already), log_path.c_str(), o.jobs);

  const bool forked =
      o.child_command.empty() && o.fork_server && !todo.empty() && prepare_fork_server(o, todo[0]);
  InterruptGuard guard;
  ChildPool pool(o.jobs, o.trial_timeout_s);
  ProgressBar progress(wanted.size(), already, stderr);
  const double t0 = monotonic_s();
  std::size_t next = 0;
  std::optional<std::string> refused;  // a child's exit 2: the input is bad, not the trial
  std::uint64_t ran = 0;
  while ((next < todo.size() || pool.running() > 0) && !g_interrupted && !refused) {
    while (next < todo.size() && pool.has_free_slot()) {
      const std::uint64_t i = todo[next++];
      if (forked) {
        const mission::SimTrialOptions t = trial_options(o, trial_seed(o.seed, i));
        pool.start_forked(i, [&t] { return mission::run_sim_trial_json(t, stdout, stderr); });
      } else {
        pool.start(i, child_argv(o, trial_seed(o.seed, i)));
      }
    }
    for (ChildResult& c : pool.wait(200)) {
      TrialRecord r;
      r.trial = c.tag;
      r.campaign_seed = o.seed;
      r.trial_seed = trial_seed(o.seed, c.tag);
      r.scenario = scenario_name;
      r.wall_time_s = c.wall_time_s;
      if (c.peak_rss_mb > 0.0) r.peak_rss_mb = c.peak_rss_mb;
      if (c.success()) {
        std::string why;
        if (auto doc = parse_sim_result(c.out, r.trial_seed, why)) {
          r.ok = true;
          r.result = std::move(*doc);
        } else {
          r.reason = "bad result: " + why;
        }
      } else if (c.exited && c.exit_code == 2 && !c.timed_out) {
        refused = one_line(c.err_tail);
        break;
      } else if (ended_from_outside(c)) {
        g_interrupted = 1;  // not the trial's outcome: it runs again on resume
        continue;
      } else {
        r.reason = c.describe();
        const std::string tail = one_line(c.err_tail);
        if (!tail.empty())
          r.reason += ": " + tail.substr(tail.size() > 400 ? tail.size() - 400 : 0);
      }
      log->append(r);
      ++ran;
      progress.trial_done(!r.ok, monotonic_s());
      done.emplace(r.trial, std::move(r));
    }
  }
  // A signal after the last trial was recorded interrupts nothing; a trial still running, not
  // started, or ended from outside (not recorded) makes the run an interrupted one.
  const bool all_recorded = std::all_of(wanted.begin(), wanted.end(),
                                        [&done](std::uint64_t i) { return done.count(i) > 0; });
  const bool interrupted = g_interrupted != 0 && !refused && !all_recorded;
  if (interrupted || refused) {
    pool.terminate_all(2.0);
    progress.finish(monotonic_s());
    if (refused) {
      std::fprintf(stderr, "labmm campaign: the child refused its input (exit 2): %s\n",
                   refused->c_str());
      if (o.json) {
        const json doc = {
            {"ok", false},
            {"error",
             {{"kind", "configuration"}, {"message", "the trial refused its input: " + *refused}}}};
        std::printf("%s\n", doc.dump(-1, ' ', false, json::error_handler_t::replace).c_str());
        std::fflush(stdout);
      }
      return 2;
    }
    std::fprintf(stderr,
                 "labmm campaign: interrupted; %zu of %zu trials recorded in %s; run the same "
                 "command again to resume\n",
                 static_cast<std::size_t>(already + ran), wanted.size(), log_path.c_str());
    // The summary of the trials recorded so far follows (summary.json, report.md, the table or
    // the JSON); trials.jsonl is what a resume reads, and it holds only whole records.
  } else {
    progress.finish(monotonic_s());
  }
  const double wall_s = monotonic_s() - t0;
  if (ran > 0) {
    std::fprintf(stderr,
                 "labmm campaign: %llu trials in %.1f s: %.2f trials/min with %zu jobs (%s)\n",
                 static_cast<unsigned long long>(ran), wall_s,
                 60.0 * static_cast<double>(ran) / std::max(wall_s, 1e-9), o.jobs,
                 forked ? "forked" : "exec'd");
  }

  std::vector<TrialRecord> in_set;
  for (std::uint64_t i : wanted) {
    const auto it = done.find(i);
    if (it != done.end()) in_set.push_back(it->second);
  }
  const std::uint64_t missing = wanted.size() - in_set.size();
  ReportContext ctx;
  ctx.title = "labmm campaign: seed " + std::to_string(o.seed) + ", " + std::to_string(o.trials) +
              " trials" + (o.shard.whole() ? "" : ", shard " + o.shard.to_string()) +
              (interrupted ? " (interrupted: " + std::to_string(missing) + " not run yet)" : "");
  ctx.details = {"scenario: " + scenario_name,
                 "trial i uses seed splitmix64(" + std::to_string(o.seed) + " ^ splitmix64(i))",
                 "this session: " + std::to_string(ran) + " trials in " +
                     std::to_string(static_cast<long>(wall_s)) + " s with " +
                     std::to_string(o.jobs) + " jobs"};
  json identity = {{"campaign_seed", o.seed},
                   {"scenario", scenario_name},
                   {"shard", o.shard.to_string()},
                   {"trial_count_requested", o.trials},
                   {"session",
                    {{"trials_run", ran},
                     {"wall_time_s", wall_s},
                     {"jobs", o.jobs},
                     {"children", forked ? "fork" : "exec"},
                     {"campaign_peak_rss_mb", self_peak_rss_mb()},
                     {"trials_per_min",
                      ran > 0 ? 60.0 * static_cast<double>(ran) / std::max(wall_s, 1e-9) : 0.0}}},
                   {"interrupted", interrupted},
                   {"trials_not_run", missing}};
  write_outputs(o.out_dir, in_set, ctx, identity, o.json);
  return interrupted ? 1 : 0;
}

int merge_campaigns(const MergeOptions& o) {
  if (o.dirs.empty()) throw CampaignInputError("--merge: give at least one directory");
  std::map<std::uint64_t, TrialRecord> by_index;
  std::map<std::uint64_t, std::string> origin;
  std::optional<std::uint64_t> seed;
  std::string scenario;
  for (const std::string& dir : o.dirs) {
    const std::string path = dir + "/trials.jsonl";
    if (!fs::is_regular_file(path)) {
      throw CampaignInputError("--merge: '" + dir + "' holds no trials.jsonl");
    }
    if (fs::exists(o.out_dir) && fs::equivalent(dir, o.out_dir)) {
      throw CampaignInputError("--out: must not be one of the --merge directories");
    }
    TrialLogContents c;
    try {
      c = read_trial_log(path);
    } catch (const TrialLogError& e) {
      throw CampaignInputError(std::string("--merge: ") + e.what());
    }
    if (c.torn_tail) {
      std::fprintf(stderr, "labmm campaign: %s: ignored a torn last line\n", path.c_str());
    }
    for (TrialRecord& r : c.records) {
      if (!seed) {
        seed = r.campaign_seed;
        scenario = r.scenario;
      }
      if (r.campaign_seed != *seed || r.scenario != scenario) {
        throw CampaignInputError("--merge: " + path + " holds campaign seed " +
                                 std::to_string(r.campaign_seed) + " / scenario " + r.scenario +
                                 ", the first directory seed " + std::to_string(*seed) +
                                 " / scenario " + scenario);
      }
      add_unique(by_index, std::move(r), path, origin);
    }
  }
  make_dir(o.out_dir, "--out");
  std::vector<TrialRecord> records;
  for (auto& [i, r] : by_index) records.push_back(r);
  write_trial_log(o.out_dir + "/trials.jsonl", records);

  std::vector<std::uint64_t> missing;
  if (o.expected_trials) {
    for (std::uint64_t i = 0; i < *o.expected_trials; ++i) {
      if (!by_index.count(i)) missing.push_back(i);
    }
  }
  ReportContext ctx;
  ctx.title = "labmm campaign (merged): seed " + (seed ? std::to_string(*seed) : "none") + ", " +
              std::to_string(records.size()) + " trials";
  std::string from = "merged from:";
  for (const std::string& d : o.dirs) from += " " + d;
  ctx.details = {"scenario: " + (scenario.empty() ? "none" : scenario), from};
  if (o.expected_trials) {
    ctx.details.push_back(std::to_string(missing.size()) + " of " +
                          std::to_string(*o.expected_trials) + " trials missing");
  }
  // The same completeness fields as a campaign's own summary, so a sharded campaign's merged
  // summary equals the single-machine one field for field.
  json identity = {{"campaign_seed", seed ? json(*seed) : json(nullptr)},
                   {"scenario", scenario},
                   {"merged_from", o.dirs},
                   {"interrupted", false},
                   {"trials_not_run", missing.size()}};
  if (o.expected_trials) identity["missing_trials"] = missing;
  write_outputs(o.out_dir, records, ctx, identity, o.json);
  if (!missing.empty()) {
    std::fprintf(stderr, "labmm campaign: %zu of %llu trials are missing from the merge\n",
                 missing.size(), static_cast<unsigned long long>(*o.expected_trials));
    return 1;  // asked for a complete set (--trials) and it is not
  }
  return 0;
}

}  // namespace labmm::firmware::campaign
