#pragma once
// The one random generator of core/vision: SplitMix64, explicitly seeded and passed in. Values are
// mapped from the raw bits here (no std::*_distribution, which differ between standard
// libraries), so a seed gives the same scene on every platform.
#include <cmath>
#include <cstdint>

namespace labmm::core::vision {

class SeededRng {
 public:
  explicit SeededRng(std::uint64_t seed) : state_(seed) {}

  std::uint64_t next_u64() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30U)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27U)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31U);
  }

  // Uniform in [0, 1) with 53 random bits.
  double uniform01() { return static_cast<double>(next_u64() >> 11U) * 0x1.0p-53; }

  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform01(); }

  // Uniform integer in [0, n) (n > 0); the modulo bias is below 2^-40 for the n used here.
  std::uint64_t index(std::uint64_t n) { return next_u64() % n; }

  bool chance(double p) { return uniform01() < p; }

  // Standard normal by Box–Muller (one value per call; the second is dropped for simplicity).
  double normal() {
    const double u1 = 1.0 - uniform01();  // (0, 1]
    const double u2 = uniform01();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }

  // A child generator whose stream does not overlap this one in practice.
  SeededRng split() { return SeededRng(next_u64() ^ 0xD1B54A32D192ED03ULL); }

 private:
  std::uint64_t state_;
};

}  // namespace labmm::core::vision
