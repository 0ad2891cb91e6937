#pragma once
// The fake child's answers as a pure function of the seed: the fake prints them, the tests
// compute the campaign's expected figures from them independently of the campaign's code.
#include <cstdint>
#include <cstdio>

#include <nlohmann/json.hpp>

namespace labmm::test {

enum class FakeBehaviour { kAnswer, kHang, kCrash, kFail, kGarbage };

inline FakeBehaviour fake_behaviour(std::uint64_t seed, std::uint64_t hang, std::uint64_t crash,
                                    std::uint64_t fail, std::uint64_t garbage) {
  if (hang > 0 && seed % hang == 4) return FakeBehaviour::kHang;
  if (crash > 0 && seed % crash == 2) return FakeBehaviour::kCrash;
  if (fail > 0 && seed % fail == 1) return FakeBehaviour::kFail;
  if (garbage > 0 && seed % garbage == 3) return FakeBehaviour::kGarbage;
  return FakeBehaviour::kAnswer;
}

struct FakeCounts {
  std::uint64_t frames, tp, fp, fn, tn, tracking, tracking_ok;
  bool success;
};

inline FakeCounts fake_counts(std::uint64_t seed) {
  FakeCounts c{};
  c.frames = 40 + seed % 23;
  c.fp = seed % 2;
  c.fn = 1 + seed % 3;
  c.tn = 4;
  c.tp = c.frames - c.fp - c.fn - c.tn;
  c.tracking = c.tp - 2;
  c.tracking_ok = c.tracking - (seed % 5 == 0 ? 1 : 0);
  c.success = seed % 6 != 0;
  return c;
}

inline double fake_pose_error_mm(std::uint64_t seed, std::uint64_t k) {
  return 0.25 + 0.05 * static_cast<double>((seed + k) % 17);
}

inline double fake_latency_ms(std::uint64_t seed, std::uint64_t k) {
  return 1.0 + 0.1 * static_cast<double>((seed / 7 + k) % 11);
}

inline nlohmann::json fake_result(std::uint64_t seed) {
  const FakeCounts c = fake_counts(seed);
  nlohmann::json errors = nlohmann::json::array(), lat = nlohmann::json::array();
  for (std::uint64_t k = 0; k < c.tp; ++k) errors.push_back(fake_pose_error_mm(seed, k));
  for (std::uint64_t k = 0; k < c.frames; ++k) lat.push_back(fake_latency_ms(seed, k));
  char hash[17];
  std::snprintf(hash, sizeof hash, "%016llx",
                static_cast<unsigned long long>(seed * 0x9E3779B97F4A7C15ULL));
  return {{"hash", hash},
          {"seed", seed},
          {"scenario", "default"},
          {"sim_time_s", 20.0},
          {"wall_time_s", 0.01},
          {"outcome", c.success ? "success" : "lost_object"},
          {"grasp_success", c.success},
          {"lift_m", c.success ? 0.06 : 0.0},
          {"held_s", c.success ? 2.0 : 0.0},
          {"perception",
           {{"frames", c.frames},
            {"true_positives", c.tp},
            {"false_positives", c.fp},
            {"false_negatives", c.fn},
            {"true_negatives", c.tn},
            {"tracking_frames", c.tracking},
            {"tracking_ok_frames", c.tracking_ok},
            {"pose_error_mm", errors},
            {"latency_ms", lat}}},
          {"events", {{{"t_s", 0.0}, {"state", "search"}, {"reason", "start"}}}}};
}

}  // namespace labmm::test
