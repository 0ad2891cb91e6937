#pragma once
// The planning pipeline behind one interface: goals to their nearest aliases, RRT-Connect (the
// default) or RRT* in bounded slices, shortcutting, then time-optimal parameterisation with
// corner blends that are re-checked against collisions (a blend that would touch an obstacle is
// shrunk, down to stopping at the corner). Replanning is a new request from the current state.
//
// The executive's planning task calls step() once per frame; plan() runs to completion for
// tools and tests. Deterministic: the seed alone fixes the result.
#include <cstdint>

#include "labmm/planners/motion/path_shortcutter.hpp"
#include "labmm/planners/motion/rrt_connect.hpp"
#include "labmm/planners/motion/rrt_star.hpp"
#include "labmm/planners/motion/time_optimal_trajectory.hpp"

namespace labmm::planners::motion {

enum class PlannerKind : std::uint8_t { kRrtConnect, kRrtStar };

const char* to_string(PlannerKind kind);

struct MotionPlannerConfig {
  PlannerKind kind = PlannerKind::kRrtConnect;
  double resolution_rad = kDefaultResolutionRad;
  std::uint64_t seed = 1;
  std::uint64_t expansions_per_step = 64;  // one slice
  RrtConnectConfig rrt_connect{};
  RrtStarConfig rrt_star{};
  ShortcutConfig shortcut{};
  bool smooth = true;
  TrajectoryLimits trajectory{};
};

struct PlanResult {
  PlannerStatus status = PlannerStatus::kIdle;
  Path raw_path;  // as the planner found it
  Path path;      // after shortcutting
  double raw_length_rad = 0.0;
  double length_rad = 0.0;
  int goal_index = -1;  // into the request's goals
  PlannerStats planner_stats;
  std::uint64_t state_checks = 0;    // everything: planning, shortcutting, blend checks
  double blend_deviation_rad = 0.0;  // the corner blend used
  TimeOptimalTrajectory trajectory;
};

class MotionPlanner {
 public:
  MotionPlanner(StateValidator& states, const JointLimits& limits, MotionPlannerConfig config = {});

  // Starts a query (goals are moved to their nearest aliases here).
  PlannerStatus begin(const PlanRequest& request);
  // One bounded slice; on success it also shortcuts and parameterises the path.
  PlannerStatus step();
  // begin() and step() to the end.
  const PlanResult& plan(const PlanRequest& request);
  // A new query from the current state (while following a trajectory) to new goals.
  PlannerStatus replan(const JointVector& current, const std::vector<JointVector>& goals);

  PlannerStatus status() const { return result_.status; }
  const PlanResult& result() const { return result_; }
  const PlanRequest& request() const { return request_; }
  MotionValidator& motions() { return motions_; }

 private:
  void finish_solution(const Path& raw, int goal_index, const PlannerStats& stats);
  bool trajectory_is_valid();

  MotionValidator motions_;
  JointLimits limits_;
  MotionPlannerConfig config_;
  RrtConnect rrt_connect_;
  RrtStar rrt_star_;
  PlanRequest request_;
  PlanResult result_;
  std::uint64_t checks_at_begin_ = 0;
};

}  // namespace labmm::planners::motion
