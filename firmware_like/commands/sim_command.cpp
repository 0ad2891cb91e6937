// `labmm sim [--scenario FILE] [--seed N] [--duration S] [--randomize] [--json]`: the whole
// mission (MissionSystem) on one simulated cell (SimCell), in virtual time, as fast as the host
// allows (INTERFACES.md §3). Without --randomize the scenario runs as written (the seed seeds
// the noise); with it, sample_trial(scenario, seed) draws the trial first (campaigns do).
// Progress (the mission's events) goes to stderr; stdout holds the result: a readable summary,
// or with --json exactly one JSON document. Exit 0 when the run completed (whatever the
// outcome), 1 on an internal error, 2 on bad input (a bad scenario file names the key).
// SIGINT/SIGTERM stop the run: the result of the frames run so far is printed (outcome
// "interrupted"), then the process ends by that signal (interrupt_scope.hpp).
#include <algorithm>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "commands/commands.hpp"
#include "commands/interrupt_scope.hpp"
#include "commands/option_checks.hpp"
#include "mission/sim_trial.hpp"

namespace labmm::firmware {

namespace {

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

void print_summary(const nlohmann::json& j) {
  const auto& p = j["perception"];
  const double sim_s = j["sim_time_s"].get<double>();
  const double wall_s = j["wall_time_s"].get<double>();
  std::printf("outcome        %s\n", j["outcome"].get<std::string>().c_str());
  std::printf("grasp success  %s (lift %.3f m, held %.2f s)\n",
              j["grasp_success"].get<bool>() ? "yes" : "no", j["lift_m"].get<double>(),
              j["held_s"].get<double>());
  std::printf(
      "perception     %llu frames: TP %llu FP %llu FN %llu TN %llu; tracking %llu/%llu ok\n",
      static_cast<unsigned long long>(p["frames"].get<std::uint64_t>()),
      static_cast<unsigned long long>(p["true_positives"].get<std::uint64_t>()),
      static_cast<unsigned long long>(p["false_positives"].get<std::uint64_t>()),
      static_cast<unsigned long long>(p["false_negatives"].get<std::uint64_t>()),
      static_cast<unsigned long long>(p["true_negatives"].get<std::uint64_t>()),
      static_cast<unsigned long long>(p["tracking_ok_frames"].get<std::uint64_t>()),
      static_cast<unsigned long long>(p["tracking_frames"].get<std::uint64_t>()));
  std::printf("pose error     median %.2f mm; pose update median %.2f ms\n",
              median(p["pose_error_mm"].get<std::vector<double>>()),
              median(p["latency_ms"].get<std::vector<double>>()));
  std::printf("time           %.1f s simulated in %.1f s wall (%.2fx real time)\n", sim_s, wall_s,
              wall_s > 0.0 ? sim_s / wall_s : 0.0);
  std::printf("run hash       %s (seed %llu)\n", j["hash"].get<std::string>().c_str(),
              static_cast<unsigned long long>(j["seed"].get<std::uint64_t>()));
}

}  // namespace

void add_sim_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand(
      "sim", "Run the mission on the simulated lab cell (virtual time, deterministic)");
  auto opt = std::make_shared<mission::SimTrialOptions>();
  cmd->add_option("--scenario", opt->scenario, "Scenario YAML (default: the embedded scene)");
  cmd->add_option("--seed", opt->seed, "Trial seed (default: the scenario's)")
      ->check(option_checks::whole_in(0, UINT64_MAX))
      ->each([opt](const std::string&) { opt->seed_given = true; });
  cmd->add_option("--duration", opt->duration_s, "Simulated seconds (default: the scenario's)")
      ->check(option_checks::finite_above(0.0, option_checks::kMaxSimDurationS));
  cmd->add_flag("--randomize", opt->randomize, "Draw the trial from the scenario's ranges");
  cmd->add_flag("--json", opt->json, "One JSON document on stdout");
  cmd->callback([opt, &exit_code] {
    const InterruptScope interrupt;
    opt->stop = InterruptScope::flag();
    if (opt->json) {
      // The campaign's fork server runs this same function in its children.
      exit_code = mission::run_sim_trial_json(*opt, stdout, stderr);
      if (exit_code == 1) InterruptScope::end_by_signal();  // the partial document is out
      return;
    }
    bool bad_input = false;
    try {
      const nlohmann::json j = mission::run_sim_trial(*opt, bad_input, stderr);
      print_summary(j);
      if (j.contains("interrupted")) InterruptScope::end_by_signal();
      exit_code = 0;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "labmm sim: %s\n", e.what());
      exit_code = bad_input ? 2 : 1;
    }
  });
}

}  // namespace labmm::firmware
