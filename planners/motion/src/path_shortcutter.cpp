#include "labmm/planners/motion/path_shortcutter.hpp"

#include <vector>

namespace labmm::planners::motion {

namespace {

// The point at arc length s along the path and the index of the segment it lies on.
JointVector point_at(const Path& path, const std::vector<double>& cumulative, double s,
                     std::size_t& segment) {
  std::size_t i = 1;
  while (i + 1 < path.size() && cumulative[i] < s) {
    ++i;
  }
  segment = i - 1;
  const double len = cumulative[i] - cumulative[i - 1];
  const double t = len > 0.0 ? (s - cumulative[i - 1]) / len : 0.0;
  return path[i - 1] + (path[i] - path[i - 1]) * t;
}

}  // namespace

ShortcutStats shortcut_path(Path& path, MotionValidator& motions, std::uint64_t seed,
                            const ShortcutConfig& config) {
  ShortcutStats stats;
  stats.length_before_rad = path_length(path);
  const std::uint64_t checks0 = motions.state_checks();
  Rng rng(seed);
  std::vector<double> cumulative;
  int failures = 0;
  for (int attempt = 0; attempt < config.random_attempts && path.size() > 2; ++attempt) {
    if (failures >= config.max_failures_in_row) {
      break;
    }
    cumulative.assign(path.size(), 0.0);
    for (std::size_t i = 1; i < path.size(); ++i) {
      cumulative[i] = cumulative[i - 1] + (path[i] - path[i - 1]).norm();
    }
    const double total = cumulative.back();
    double s0 = rng.uniform(0.0, total);
    double s1 = rng.uniform(0.0, total);
    if (s0 > s1) {
      std::swap(s0, s1);
    }
    std::size_t seg0 = 0;
    std::size_t seg1 = 0;
    const JointVector p0 = point_at(path, cumulative, s0, seg0);
    const JointVector p1 = point_at(path, cumulative, s1, seg1);
    if (seg0 == seg1) {  // same segment: already straight
      ++failures;
      continue;
    }
    if (!motions.check_motion(p0, p1)) {
      ++failures;
      continue;
    }
    // path[0..seg0], p0, p1, path[seg1+1..]
    Path next;
    next.reserve(path.size());
    next.insert(next.end(), path.begin(), path.begin() + static_cast<long>(seg0) + 1);
    next.push_back(p0);
    next.push_back(p1);
    next.insert(next.end(), path.begin() + static_cast<long>(seg1) + 1, path.end());
    path.swap(next);
    ++stats.shortcuts_taken;
    failures = 0;
  }
  // Greedy waypoint removal: the random cuts leave near-collinear points behind.
  for (std::size_t i = 1; i + 1 < path.size();) {
    if (motions.check_motion(path[i - 1], path[i + 1])) {
      path.erase(path.begin() + static_cast<long>(i));
    } else {
      ++i;
    }
  }
  // Drop exact duplicates (a cut that started on a waypoint).
  for (std::size_t i = 1; i < path.size();) {
    if ((path[i] - path[i - 1]).norm() < 1e-12) {
      path.erase(path.begin() + static_cast<long>(i));
    } else {
      ++i;
    }
  }
  stats.length_after_rad = path_length(path);
  stats.state_checks = motions.state_checks() - checks0;
  return stats;
}

}  // namespace labmm::planners::motion
