#pragma once
// Which trials a campaign runs, and with which seeds. Trial i of campaign seed S uses trial seed
// splitmix64(S ^ splitmix64(i)) (INTERFACES.md §4): a pure function of (S, i), so a shard, a
// resumed run and a merged array job all draw exactly the trials a single run would.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace labmm::firmware::campaign {

// Vigna's SplitMix64 output function applied to x + golden gamma (the generator's first output
// for state x). Bijective on 64 bits, so distinct trial indices give distinct inner values.
constexpr std::uint64_t splitmix64(std::uint64_t x) {
  std::uint64_t z = x + 0x9E3779B97F4A7C15ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

constexpr std::uint64_t trial_seed(std::uint64_t campaign_seed, std::uint64_t trial_index) {
  return splitmix64(campaign_seed ^ splitmix64(trial_index));
}

// `--shard I/N`: the I-th (0-based, as SLURM_ARRAY_TASK_ID from 0 and Kubernetes'
// JOB_COMPLETION_INDEX) of N disjoint slices. Trial i belongs to slice i mod N: interleaved, so
// every slice gets the same mix of early and late trials and slice sizes differ by at most one.
struct Shard {
  std::uint64_t index = 0;
  std::uint64_t count = 1;

  bool contains(std::uint64_t trial) const { return trial % count == index; }
  bool whole() const { return count == 1; }
  std::string to_string() const;
};

// Parses "I/N" with 0 <= I < N; nullopt (and the reason in `error`) otherwise.
std::optional<Shard> parse_shard(const std::string& text, std::string& error);

// The trial indices of `shard` among 0..trials-1, ascending.
std::vector<std::uint64_t> shard_trials(std::uint64_t trials, const Shard& shard);

}  // namespace labmm::firmware::campaign
