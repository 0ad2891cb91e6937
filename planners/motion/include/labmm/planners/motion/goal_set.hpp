#pragma once
// Goals as the planners want them: every IK branch moved to its ±2π alias nearest to the start
// (per joint, within the limits). On a UR arm each joint turns ±2π, so a goal has up to 64
// equivalent configurations; planning to a far alias makes a query needlessly long and hard.
#include <vector>

#include "labmm/core/robot/dh_model.hpp"
#include "labmm/core/robot/types.hpp"
#include "labmm/planners/motion/state_validator.hpp"

namespace labmm::planners::motion {

// q with each joint shifted by a multiple of 2π to lie closest to reference, within limits.
JointVector nearest_alias(const JointVector& q, const JointVector& reference,
                          const JointLimits& limits);

// nearest_alias() of every goal, duplicates (within 1e-9 rad) removed, order kept.
std::vector<JointVector> nearest_alias_goals(const std::vector<JointVector>& goals,
                                             const JointVector& start, const JointLimits& limits);

// A flange pose as goals: every analytic IK branch (core/robot's solve_ik), each at its alias
// nearest to the start. Empty when the pose is out of reach.
std::vector<JointVector> goals_from_pose(const core::robot::ArmModel& model,
                                         const core::robot::Pose& T_dhbase_flange,
                                         const JointVector& start, const JointLimits& limits);

}  // namespace labmm::planners::motion
