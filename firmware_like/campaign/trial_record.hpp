#pragma once
// One line of trials.jsonl: a trial's identity (index, seeds, scenario), whether its child
// produced a valid result, and that result (the `labmm sim --json` document, INTERFACES.md §3)
// or the reason it did not. Failed trials are records too, so nothing a child did is lost.
#include <cstdint>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

namespace labmm::firmware::campaign {

struct TrialRecord {
  std::uint64_t trial = 0;          // index in the campaign
  std::uint64_t trial_seed = 0;     // trial_seed(campaign_seed, trial)
  std::uint64_t campaign_seed = 0;  // the campaign's --seed
  std::string scenario;             // the --scenario argument, or "default"
  bool ok = false;                  // the child exited 0 with a valid §3 document
  std::string reason;               // why not (empty when ok)
  double wall_time_s = 0.0;         // child's lifetime, measured by the campaign
  nlohmann::json result;            // the child's document (null when not ok)
  // The child's peak resident set in MiB (ru_maxrss), when measured (logs before it lack it).
  std::optional<double> peak_rss_mb;

  nlohmann::json to_json() const;
  // Parses one line; nullopt (and the reason in `error`) when it is not a record.
  static std::optional<TrialRecord> from_json(const nlohmann::json& j, std::string& error);

  // Same trial with the same deterministic outcome: identity, status, and for completed trials
  // the topic-log hash (wall times and latencies differ between runs of the same trial).
  bool same_trial_result(const TrialRecord& other) const;
};

// Checks a child's stdout against INTERFACES.md §3 (the keys the summary reads, with their
// types). Returns the parsed document, or nullopt and a reason naming the key.
std::optional<nlohmann::json> parse_sim_result(const std::string& stdout_text,
                                               std::uint64_t expected_seed, std::string& error);

}  // namespace labmm::firmware::campaign
