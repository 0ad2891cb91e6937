#include "labmm/planners/motion/planner_types.hpp"

namespace labmm::planners::motion {

const char* to_string(PlannerStatus status) {
  switch (status) {
    case PlannerStatus::kIdle:
      return "idle";
    case PlannerStatus::kRunning:
      return "running";
    case PlannerStatus::kSolved:
      return "solved";
    case PlannerStatus::kStartInvalid:
      return "start_invalid";
    case PlannerStatus::kGoalInvalid:
      return "goal_invalid";
    case PlannerStatus::kBudgetExhausted:
      return "no_path_within_budget";
  }
  return "unknown";
}

double path_length(const Path& path) {
  double length = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) {
    length += (path[i] - path[i - 1]).norm();
  }
  return length;
}

}  // namespace labmm::planners::motion
