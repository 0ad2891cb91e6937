#pragma once
// Choosing among IK branches: ±2π aliases within the joint limits, the branch nearest to the
// current configuration (weighted), and continuity while tracking a moving target.
#include <array>

#include "labmm/core/robot/dh_model.hpp"
#include "labmm/core/robot/inverse_kinematics.hpp"
#include "labmm/core/robot/types.hpp"

namespace labmm::core::robot {

// Every ±2π variant of q whose joints stay within the model's limits (the original first). A UR
// arm has ±2π ranges, so each joint has at most two variants: at most 64 per configuration.
struct AliasSet {
  std::array<Joints, 64> q{};
  int count = 0;
};
AliasSet aliases_within_limits(const ArmModel& model, const Joints& q_rad);

// The variant of q (per joint ±2π within limits) closest to q_ref. Per joint because the
// weighted distance is a sum over joints.
Joints nearest_alias(const ArmModel& model, const Joints& q_rad, const Joints& q_ref_rad);

// Weighted distance Σ w_i |q_i - r_i| used to rank branches (larger weights on the proximal
// joints make big base swings costlier than wrist flips).
double weighted_distance(const Joints& q_rad, const Joints& q_ref_rad, const Joints& weights);

struct NearestBranch {
  int index = -1;  // into IkSolutions::q; -1 when there are no solutions
  Joints q{};      // that branch moved to its alias nearest to q_ref
  double distance = 0.0;
};
NearestBranch nearest_branch(const ArmModel& model, const IkSolutions& solutions,
                             const Joints& q_ref_rad, const Joints& weights);

// Default weights for nearest_branch: 2, 2, 1.5, 1, 1, 1 (moving the base or shoulder sweeps the
// whole arm).
Joints default_branch_weights();

// Tracking a target pose frame after frame: each update picks the branch nearest to the previous
// output and refuses a step larger than max_step_rad on any joint (a branch flip or a jump
// through a singularity), keeping the previous configuration. Allocation-free.
class IkTracker {
 public:
  enum class Result : std::uint8_t { kOk, kUnreachable, kJumpRejected };

  IkTracker(const ArmModel& model, const Joints& q_start_rad, double max_step_rad,
            const Joints& weights = default_branch_weights());

  Result update(const Pose& T_dhbase_flange);
  const Joints& q() const { return q_; }
  IkStatus last_status() const { return last_status_; }
  void reset(const Joints& q_rad) { q_ = q_rad; }

 private:
  const ArmModel* model_;
  Joints q_;
  Joints weights_;
  double max_step_rad_;
  IkStatus last_status_ = IkStatus::kOk;
};

}  // namespace labmm::core::robot
