#pragma once
// One simulated trial of the mission (what `labmm sim` runs, INTERFACES.md §3): a SimCell for the
// scenario and seed, a MissionSystem wired to it, the VirtualExecutive on the cell's clock, run
// until the mission ends or the duration is reached, scored against ground truth
// (trial_scorer.hpp). Returns the §3 JSON document. In-process, so tests call it directly.
#include <cstdint>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

namespace labmm::firmware::mission {

struct SimTrialOptions {
  std::string scenario;  // YAML file; empty: the embedded default scene
  std::uint64_t seed = 0;
  bool seed_given = false;  // false: the scenario's seed
  double duration_s = 0.0;  // 0: the scenario's
  bool randomize = false;   // sample_trial(scenario, seed) first
  bool json = false;        // (the command's output format; unused by the trial itself)
};

// Throws config::ConfigError for a bad scenario (bad_input set) and std::exception otherwise.
// Progress lines (the mission's events) go to `progress` when it is not null.
nlohmann::json run_sim_trial(const SimTrialOptions& options, bool& bad_input, std::FILE* progress);

}  // namespace labmm::firmware::mission
