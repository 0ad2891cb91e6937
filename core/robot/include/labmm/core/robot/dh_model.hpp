#pragma once
// Standard (distal) Denavit-Hartenberg models of the UR arms.
//
// Link i maps frame i-1 to frame i as Rz(θi + theta_offset_i) · Tz(d_i) · Tx(a_i) · Rx(α_i), the
// convention of UR's published tables and of KDL::Frame::DH. Frame 0 is the "DH base" (z up along
// joint 1), frame 6 the flange (ROS ur_description calls this frame tool0).
//
// Nominal tables (shared/specs/robot_facts.md, UR's published figures):
//   UR5e   d1 0.1625   a2 -0.425 a3 -0.3922  d4 0.1333  d5 0.0997  d6 0.0996
//   UR5    d1 0.089159 a2 -0.425 a3 -0.39225 d4 0.10915 d5 0.09465 d6 0.0823
// The source paper's table is labelled UR5e but holds the UR5 values (with d5 typed 0.09456);
// using it for a UR5e puts the flange about 80 mm off (docs/robot.md).
#include <array>
#include <optional>
#include <string_view>

#include "labmm/core/robot/types.hpp"

namespace labmm::core::robot {

struct DhParams {
  std::array<double, kDof> a_m{};
  std::array<double, kDof> d_m{};
  std::array<double, kDof> alpha_rad{};
  std::array<double, kDof> theta_offset_rad{};  // added to the joint angle (0 on nominal UR arms)
};

// A kinematic model: DH table, its precomputed cos/sin α, and the joint limits.
struct ArmModel {
  std::string_view name;  // "ur5e", "ur5" or a caller's static string
  DhParams dh;
  std::array<double, kDof> cos_alpha{};  // filled by finalize()
  std::array<double, kDof> sin_alpha{};
  Joints q_min_rad = Joints::Constant(-2.0 * 3.14159265358979323846);
  Joints q_max_rad = Joints::Constant(2.0 * 3.14159265358979323846);
  Joints qd_max_rad_s = Joints::Constant(3.14159265358979323846);
  // True when the table has the nominal UR structure the analytic IK assumes (a1 = d2 = d3 = a4 =
  // a5 = a6 = 0, α = π/2, 0, 0, π/2, -π/2, 0, no θ offsets). A calibrated model is not nominal:
  // its IK is the analytic solution of the nominal model refined by Newton steps.
  bool nominal_ur = true;

  // Recomputes cos/sin α and nominal_ur after the table was edited.
  void finalize();
};

// UR5e (e-Series): joint range ±2π, 180°/s on every joint.
ArmModel ur5e_model();
// UR5 (CB3): same limits.
ArmModel ur5_model();
// The model a configuration or command line names ("ur5e", "ur5"); nullopt when unknown.
std::optional<ArmModel> model_by_name(std::string_view name);

}  // namespace labmm::core::robot
