#pragma once
// One simulated trial of the mission (what `labmm sim` runs, INTERFACES.md §3): a SimCell for the
// scenario and seed, a MissionSystem wired to it, the VirtualExecutive on the cell's clock, run
// until the mission ends or the duration is reached, scored against ground truth
// (trial_scorer.hpp). Returns the §3 JSON document. In-process, so tests call it directly.
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

namespace labmm::drivers::sim::world {
class SimCell;
}
namespace labmm::firmware {
class MissionSystem;
}

namespace labmm::firmware::mission {

// Called after every executive frame with the simulated time: a test injects faults here (the
// simulated drives', the emulator's, the operator's).
using SimTrialHook =
    std::function<void(double t_s, drivers::sim::world::SimCell& cell, MissionSystem& system)>;

struct SimTrialOptions {
  std::string scenario;  // YAML file; empty: the embedded default scene
  std::uint64_t seed = 0;
  bool seed_given = false;  // false: the scenario's seed
  double duration_s = 0.0;  // 0: the scenario's
  bool randomize = false;   // sample_trial(scenario, seed) first
  bool json = false;        // (the command's output format; unused by the trial itself)
  SimTrialHook each_frame;  // empty: none
  // A signal handler's flag: once non-zero the trial stops at the next frame and the document
  // says "outcome": "interrupted", "interrupted": true (the figures of the frames run so far).
  const volatile std::sig_atomic_t* stop = nullptr;
};

// Throws config::ConfigError for a bad scenario (bad_input set) and std::exception otherwise.
// Progress lines (the mission's events) go to `progress` when it is not null.
nlohmann::json run_sim_trial(const SimTrialOptions& options, bool& bad_input, std::FILE* progress);

// `labmm sim --json` for one trial, callable in-process (the campaign's fork server runs it in a
// forked child): the §3 document as one line on `out`, the progress and any error on `err`.
// Returns the command's exit code: 0 done, 1 internal error or interrupted (the
// command then ends by the signal), 2 bad input (a bad
// scenario). On an error `out` holds {"ok": false, "error": {"kind", "message"}} instead.
int run_sim_trial_json(const SimTrialOptions& options, std::FILE* out, std::FILE* err);

// Fills the process-wide caches that a trial of `options` reads (the object template's
// features) without running it, so that processes forked afterwards start warm. Never changes
// a trial's result; throws what loading the scenario throws.
void warm_sim_trial(const SimTrialOptions& options);

}  // namespace labmm::firmware::mission
