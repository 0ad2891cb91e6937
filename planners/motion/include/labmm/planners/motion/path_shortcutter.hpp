#pragma once
// Shortens a collision-free joint-space path while keeping it collision-free: random shortcuts
// between two points anywhere on the path (not only waypoints), then a greedy pass that drops
// every waypoint whose neighbours see each other. Deterministic for a seed.
#include <cstdint>

#include "labmm/planners/motion/motion_validator.hpp"
#include "labmm/planners/motion/planner_types.hpp"
#include "labmm/planners/motion/rng.hpp"

namespace labmm::planners::motion {

struct ShortcutConfig {
  int random_attempts = 60;      // shortcut tries between random points of the path
  int max_failures_in_row = 20;  // stop early when the path stops improving
};

struct ShortcutStats {
  double length_before_rad = 0.0;
  double length_after_rad = 0.0;
  int shortcuts_taken = 0;
  std::uint64_t state_checks = 0;
};

ShortcutStats shortcut_path(Path& path, MotionValidator& motions, std::uint64_t seed,
                            const ShortcutConfig& config = {});

}  // namespace labmm::planners::motion
