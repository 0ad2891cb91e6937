#pragma once
// The benchmark's 50 seeded queries in the default lab scene: from a pose over the table into a
// shelf compartment and back (alternating). Poses are drawn from boxes of positions with the
// tool pointing down (table) or into the shelf (+y); every IK branch that is collision-free is a
// goal (moved to its alias nearest the start); the start is one collision-free branch.
#include <cstdint>
#include <string>
#include <vector>

#include "labmm/core/robot/dh_model.hpp"
#include "labmm/planners/collision/arm_collision_checker.hpp"
#include "labmm/planners/motion/planner_types.hpp"

namespace labmm::bench {

struct PlanningQuery {
  std::string kind;  // "table_to_shelf" or "shelf_to_table"
  planners::motion::PlanRequest request;
};

std::vector<PlanningQuery> make_planning_queries(const core::robot::ArmModel& model,
                                                 planners::collision::ArmCollisionChecker& checker,
                                                 const planners::motion::JointLimits& limits,
                                                 int count, std::uint64_t seed);

}  // namespace labmm::bench
