#pragma once
// The source's grasp angles, read from the rotation of the adapted grasp T_g':
//   ψ = atan2(r32, r33),  θ = atan2(-r31, √(r32² + r33²)),  φ = atan2(r21, r11)
// (r_ij 1-based). They are the roll, pitch and yaw of R = Rz(φ) · Ry(θ) · Rx(ψ), θ in [-π/2, π/2];
// at θ = ±π/2 only ψ ∓ φ is defined and atan2 returns one representative.
#include <Eigen/Core>

namespace labmm::planners::grasp {

struct GraspAngles {
  double psi_rad = 0.0;    // about x (roll)
  double theta_rad = 0.0;  // about y (pitch)
  double phi_rad = 0.0;    // about z (yaw)
};

GraspAngles grasp_angles(const Eigen::Matrix3d& R);

// R = Rz(φ) · Ry(θ) · Rx(ψ): the rotation the three angles describe.
Eigen::Matrix3d rotation_from_grasp_angles(const GraspAngles& a);

}  // namespace labmm::planners::grasp
