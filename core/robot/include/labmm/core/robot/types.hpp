#pragma once
// Fixed-size value types shared by every robot-model function. All of them live on the stack:
// nothing in core/robot allocates after a model is built, so IK and FK may run in cyclic tasks.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace labmm::core::robot {

inline constexpr int kDof = 6;

// Joint angles (rad), velocities (rad/s), margins: one value per arm joint, joint 1 first.
using Joints = Eigen::Matrix<double, kDof, 1>;

// A rigid transform T_a_b: maps coordinates in frame b to frame a (metres).
using Pose = Eigen::Isometry3d;

// Geometric Jacobian: rows [v; ω] (linear velocity of the reference point, then angular).
using Jacobian = Eigen::Matrix<double, 6, kDof>;

}  // namespace labmm::core::robot
