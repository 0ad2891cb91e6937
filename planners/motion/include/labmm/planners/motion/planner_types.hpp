#pragma once
// Requests, status and statistics shared by the sampling planners.
#include <cstdint>
#include <vector>

#include "labmm/planners/motion/state_validator.hpp"

namespace labmm::planners::motion {

enum class PlannerStatus : std::uint8_t {
  kIdle,             // no request yet
  kRunning,          // call step() again
  kSolved,           // path() holds a solution
  kStartInvalid,     // the start is outside the limits or in collision
  kGoalInvalid,      // every goal is outside the limits or in collision
  kBudgetExhausted,  // no path within the expansion budget (or the node capacity)
};

const char* to_string(PlannerStatus status);

// A query: one start, one or more goal configurations (IK branches and their ±2π aliases);
// reaching any goal solves it.
struct PlanRequest {
  JointVector start = JointVector::Zero();
  std::vector<JointVector> goals;
};

struct PlannerStats {
  std::uint64_t expansions = 0;  // iterations of the main loop
  std::uint64_t nodes = 0;       // states stored in the trees
  std::uint64_t motion_checks = 0;
  std::uint64_t state_checks = 0;
};

using Path = std::vector<JointVector>;

// Euclidean joint-space length (rad), the cost every planner minimises.
double path_length(const Path& path);

}  // namespace labmm::planners::motion
