#include "labmm/planners/motion/motion_planner.hpp"

#include <cmath>

#include "labmm/planners/motion/goal_set.hpp"

namespace labmm::planners::motion {

const char* to_string(PlannerKind kind) {
  return kind == PlannerKind::kRrtStar ? "rrtstar" : "rrtconnect";
}

MotionPlanner::MotionPlanner(StateValidator& states, const JointLimits& limits,
                             MotionPlannerConfig config)
    : motions_(states, config.resolution_rad),
      limits_(limits),
      config_(config),
      rrt_connect_(motions_, limits, config.rrt_connect),
      rrt_star_(motions_, limits, config.rrt_star) {}

PlannerStatus MotionPlanner::begin(const PlanRequest& request) {
  request_.start = request.start;
  request_.goals = nearest_alias_goals(request.goals, request.start, limits_);
  result_ = PlanResult{};
  checks_at_begin_ = motions_.state_checks();
  result_.status = config_.kind == PlannerKind::kRrtStar
                       ? rrt_star_.start(request_, config_.seed)
                       : rrt_connect_.start(request_, config_.seed);
  if (result_.status == PlannerStatus::kSolved) {
    if (config_.kind == PlannerKind::kRrtStar) {
      finish_solution(rrt_star_.path(), rrt_star_.goal_index(), rrt_star_.stats());
    } else {
      finish_solution(rrt_connect_.path(), rrt_connect_.goal_index(), rrt_connect_.stats());
    }
  }
  result_.state_checks = motions_.state_checks() - checks_at_begin_;
  return result_.status;
}

PlannerStatus MotionPlanner::step() {
  if (result_.status != PlannerStatus::kRunning) {
    return result_.status;
  }
  if (config_.kind == PlannerKind::kRrtStar) {
    result_.status = rrt_star_.step(config_.expansions_per_step);
    result_.planner_stats = rrt_star_.stats();
    if (result_.status == PlannerStatus::kSolved) {
      finish_solution(rrt_star_.path(), rrt_star_.goal_index(), rrt_star_.stats());
    }
  } else {
    result_.status = rrt_connect_.step(config_.expansions_per_step);
    result_.planner_stats = rrt_connect_.stats();
    if (result_.status == PlannerStatus::kSolved) {
      finish_solution(rrt_connect_.path(), rrt_connect_.goal_index(), rrt_connect_.stats());
    }
  }
  result_.state_checks = motions_.state_checks() - checks_at_begin_;
  return result_.status;
}

const PlanResult& MotionPlanner::plan(const PlanRequest& request) {
  begin(request);
  while (step() == PlannerStatus::kRunning) {
  }
  return result_;
}

PlannerStatus MotionPlanner::replan(const JointVector& current,
                                    const std::vector<JointVector>& goals) {
  PlanRequest request;
  request.start = current;
  request.goals = goals;
  return begin(request);
}

void MotionPlanner::finish_solution(const Path& raw, int goal_index, const PlannerStats& stats) {
  result_.raw_path = raw;
  result_.raw_length_rad = path_length(raw);
  result_.goal_index = goal_index;
  result_.planner_stats = stats;
  result_.path = raw;
  if (config_.smooth) {
    // A seed derived from the query's seed: shortcutting stays deterministic yet does not
    // replay the planner's own sample sequence.
    shortcut_path(result_.path, motions_, config_.seed ^ 0x5DEECE66DULL, config_.shortcut);
  }
  result_.length_rad = path_length(result_.path);
  TrajectoryLimits limits = config_.trajectory;
  for (int attempt = 0; attempt < 5; ++attempt) {
    result_.trajectory.build(result_.path, limits);
    if (limits.max_deviation_rad <= 0.0 || trajectory_is_valid()) {
      break;
    }
    limits.max_deviation_rad = attempt == 3 ? 0.0 : 0.5 * limits.max_deviation_rad;
  }
  result_.blend_deviation_rad = limits.max_deviation_rad;
}

bool MotionPlanner::trajectory_is_valid() {
  // The blends leave the checked polyline by up to max_deviation: check the parameterised path
  // itself at the planning resolution.
  const TimeOptimalTrajectory& traj = result_.trajectory;
  const double length = traj.path_length_rad();
  const std::optional<int> steps = motion_steps(length, config_.resolution_rad);
  if (!steps) {
    return false;  // not checkable: the caller falls back to the checked polyline
  }
  const int n = *steps;
  for (int i = 1; i < n; ++i) {
    if (!motions_.check_state(traj.position_at(length * i / n))) {
      return false;
    }
  }
  return true;
}

}  // namespace labmm::planners::motion
