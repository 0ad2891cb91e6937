#pragma once
// The score of one arm configuration reaching a grasp, and the IK branch it belongs to.
//
// objective = w_s · log(|det J| / det_ref)                 smooth singularity margin
//           - w_l · Σ_i max(0, 1 - margin_i / zone)²        joint-limit margin (0 far from limits)
//           - w_d · Σ_i w_i |q_i - q_current_i|             distance from the current configuration
// |det J| = |a2·a3·sin θ3·sin θ5·shoulder| is Yoshikawa's manipulability of the 6×6 Jacobian, so
// its log is the sum of the logs of the three singularity factors (elbow, wrist, shoulder);
// det_ref = |a2·a3|·(|a2|+|a3|+d5) makes it ≤ 0. With w_d = 0 and the joints far from their
// limits the objective ranks grasps exactly as manipulability does.
//
// Branch: the signs of the three factors (shoulder, wrist, elbow), 0..7. A branch can only change
// through a singularity, so the sign bits name the same branch while the object moves.
#include <cstdint>

#include "labmm/core/robot/dh_model.hpp"
#include "labmm/core/robot/jacobian.hpp"
#include "labmm/core/robot/types.hpp"

namespace labmm::planners::grasp {

using core::robot::Joints;

struct ObjectiveWeights {
  double singularity = 1.0;
  double joint_limit = 1.0;
  double joint_limit_zone_rad = 0.35;
  double distance = 0.05;  // per weighted rad (default_branch_weights: 2, 2, 1.5, 1, 1, 1)
};

struct Constraints {
  double min_clearance_m = 0.005;
  // Each singularity factor normalised to 1 at its best (SingularityMargins::min_normalised)
  // must stay above this: closer than that the arm's joint speeds blow up.
  double singular_floor = 0.02;
};

// Why a configuration (or a whole selection) is not usable, in the order the checks run.
enum class Infeasible : std::uint8_t { kNone, kUnreachable, kJointLimits, kSingular, kCollision };
const char* to_string(Infeasible reason);

int branch_of(const core::robot::ArmModel& model, const Joints& q_rad);

struct ConfigScore {
  Joints q_rad = Joints::Zero();
  core::robot::SingularityMargins margins{};
  double manipulability = 0.0;          // |det J|
  double joint_limit_margin_rad = 0.0;  // smallest over the joints
  double distance_rad = 0.0;            // weighted, 0 without a current configuration
  double objective = 0.0;               // without the clearance (a constraint)
  int branch = -1;
  Infeasible failed = Infeasible::kNone;  // kUnreachable/kJointLimits/kSingular; kCollision later
};

// Scores q (moved to its ±2π alias nearest to q_current when one is given).
ConfigScore score_configuration(const core::robot::ArmModel& model, const Joints& q_rad,
                                const Joints* q_current_rad, const ObjectiveWeights& weights,
                                const Constraints& constraints);

}  // namespace labmm::planners::grasp
