#pragma once
// Geometric Jacobian, manipulability and singularity / joint-limit margins.
//
// For a UR arm det J = a2·a3·sin θ3·sin θ5·(a2·cos θ2 + a3·cos θ23 + d5·sin θ234) (independent
// of the reference point and of the frame the Jacobian is expressed in). Each factor is a
// distance to one singularity: elbow (sin θ3), wrist (sin θ5) and shoulder (the wrist point's
// distance from the joint-1 axis beyond d4, in metres).
#include "labmm/core/robot/dh_model.hpp"
#include "labmm/core/robot/types.hpp"

namespace labmm::core::robot {

// Rows [v; ω] in the DH base frame, v of the point `point_in_flange` (default: the flange
// origin; pass T_flange_tcp's translation for the TCP).
Jacobian jacobian_base(const ArmModel& model, const Joints& q_rad,
                       const Eigen::Vector3d& point_in_flange = Eigen::Vector3d::Zero());

// The same Jacobian expressed in the flange's axes (tool frame).
Jacobian jacobian_tool(const ArmModel& model, const Joints& q_rad,
                       const Eigen::Vector3d& point_in_flange = Eigen::Vector3d::Zero());

// Yoshikawa's measure sqrt(det(J·Jᵀ)) (= |det J| for the 6×6 arm Jacobian).
double manipulability(const Jacobian& J);

struct SingularityMargins {
  double elbow_sin = 0.0;   // |sin θ3|
  double wrist_sin = 0.0;   // |sin θ5|
  double shoulder_m = 0.0;  // |a2·cos θ2 + a3·cos θ23 + d5·sin θ234|
  double det_j = 0.0;       // signed product a2·a3·sin θ3·sin θ5·shoulder factor
  // The smallest of the three, each normalised to 1 at its best (shoulder by the reach
  // |a2| + |a3| + d5): a single "how close to any singularity" figure for planners.
  double min_normalised = 0.0;
};
SingularityMargins singularity_margins(const ArmModel& model, const Joints& q_rad);

// Per joint, the distance (rad) to the nearer joint limit; negative outside the limits.
Joints joint_limit_margins(const ArmModel& model, const Joints& q_rad);

}  // namespace labmm::core::robot
