#pragma once
// The calibrated model: every UR arm leaves the factory with per-joint DH corrections
// (delta_theta, delta_a, delta_d, delta_alpha; the controller's calibration.conf, and the
// primary interface's KinematicsInfo package, which reports the corrected table). The true arm
// differs from the nominal table by up to a few millimetres, which the nominal analytic IK cannot
// express: solve_ik_calibrated() takes the nominal analytic branches as seeds and refines each with
// a few Newton steps on the calibrated FK.
#include <array>

#include "labmm/core/robot/dh_model.hpp"
#include "labmm/core/robot/inverse_kinematics.hpp"
#include "labmm/core/robot/types.hpp"

namespace labmm::core::robot {

struct DhCalibration {
  std::array<double, kDof> delta_theta_rad{};
  std::array<double, kDof> delta_a_m{};
  std::array<double, kDof> delta_d_m{};
  std::array<double, kDof> delta_alpha_rad{};
};

// nominal + deltas (θ deltas go to theta_offset_rad). The result is not nominal_ur unless every
// delta is zero.
ArmModel calibrated_model(const ArmModel& nominal, const DhCalibration& calibration);

// The deltas from the corrected table a controller reports (KinematicsInfo dh_theta/a/d/alpha):
// reported minus nominal; θ is reported as the offset itself.
DhCalibration calibration_from_reported(const ArmModel& nominal,
                                        const std::array<double, kDof>& dh_theta,
                                        const std::array<double, kDof>& dh_a,
                                        const std::array<double, kDof>& dh_d,
                                        const std::array<double, kDof>& dh_alpha);

// Newton refinement budget and its stopping tolerance on the pose error (m and rad).
inline constexpr int kCalibratedNewtonSteps = 6;
inline constexpr double kCalibratedTolerance = 1e-12;

// All branches for a calibrated arm. `nominal` must be the nominal_ur model the calibration was
// applied to. A branch whose Newton refinement does not reach 1e-10 is dropped; when none
// remains the status is kUnreachable. Allocation-free (fixed-size LU).
IkSolutions solve_ik_calibrated(const ArmModel& calibrated, const ArmModel& nominal,
                                const Pose& T_dhbase_flange, double q6_hint_rad = 0.0,
                                int newton_steps = kCalibratedNewtonSteps);

// One pose error as a 6-vector [Δp; Δω] (target minus current, rotation as axis·angle in the
// base frame): the residual the refinement drives to zero.
Eigen::Matrix<double, 6, 1> pose_error(const Pose& target, const Pose& current);

}  // namespace labmm::core::robot
