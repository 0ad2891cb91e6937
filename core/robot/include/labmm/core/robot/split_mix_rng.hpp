#pragma once
// A tiny explicitly seeded generator (SplitMix64) for the Monte-Carlo workspace analysis and the
// tests. Bits are mapped to doubles by hand: no std::*_distribution, whose output differs between
// standard libraries (shared/ARCHITECTURE.md, determinism rules).
#include <cstdint>

namespace labmm::core::robot {

class SplitMixRng {
 public:
  explicit SplitMixRng(std::uint64_t seed) : state_(seed) {}

  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30U)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27U)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31U);
  }
  // Uniform in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(next() >> 11U) * 0x1.0p-53; }
  // Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

 private:
  std::uint64_t state_;
};

}  // namespace labmm::core::robot
