#pragma once
// Messages of the grasp selection (planners/grasp): the grasp chosen for the latest object pose,
// published by the grasp task on completion of each selection (sliced over several 50 Hz frames).
// Poses are 16 numbers row-major in the arm's DH base frame (metres), as on the command line.
#include <array>
#include <cstdint>
#include <type_traits>

namespace labmm::core::runtime {

struct GraspChoiceMsg {
  // planners::grasp::Infeasible: 0 a feasible grasp, 1 unreachable, 2 joint limits, 3 singular,
  // 4 collision.
  enum Status : std::uint8_t { kOk = 0, kUnreachable, kJointLimits, kSingular, kCollision };

  std::int64_t stamp_ns = 0;         // frame the selection completed in
  std::int64_t object_stamp_ns = 0;  // stamp of the object pose it was selected for
  std::uint8_t status = kUnreachable;
  std::int8_t branch = -1;                // IK branch (signs of the shoulder, wrist, elbow factors)
  std::uint8_t kept_previous_branch = 0;  // hysteresis held the branch while following
  std::uint16_t evaluations = 0;
  std::array<double, 16> T_base_tcp{};
  std::array<double, 16> T_base_pre_grasp{};
  std::array<double, 6> q_rad{};
  double opening_m = 0.0;               // finger opening before closing
  double manipulability = 0.0;          // Yoshikawa, |det J|
  double min_singularity_factor = 0.0;  // smallest normalised factor (elbow, wrist, shoulder)
  double joint_limit_margin_rad = 0.0;
  double clearance_m = 0.0;
  double psi_rad = 0.0;  // the source's grasp angles of T_base_tcp
  double theta_rad = 0.0;
  double phi_rad = 0.0;
};
static_assert(std::is_trivially_copyable_v<GraspChoiceMsg>);

}  // namespace labmm::core::runtime
