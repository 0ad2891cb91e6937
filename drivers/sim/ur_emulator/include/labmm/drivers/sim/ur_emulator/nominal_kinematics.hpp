#pragma once
// The arm's kinematics as the emulated controller reports it: DH tables (primary interface
// ConfigurationData / KinematicsInfo) and actual_TCP_pose, both from core/robot's UR5e / UR5
// models. The pose function is injectable (UrEmulatorConfig::tcp_pose), e.g. for a calibrated
// model that differs from the nominal one.
#include <functional>

#include "labmm/drivers/sim/ur_emulator/joint_model.hpp"

namespace labmm::drivers::sim {

struct DhParameters {
  Joints a_m{};
  Joints d_m{};
  Joints alpha_rad{};
  Joints theta_rad{};
};

DhParameters nominal_dh(ArmModel model);
// Flange pose in the base frame as UR reports it: x, y, z [m], rotation vector [rad]
// (core/robot's fk_flange of the model's nominal table).
Joints flange_pose(ArmModel model, const Joints& q_rad);
// a ∘ b of two poses in that form (the TCP pose: the flange pose composed with the TCP offset).
Joints compose_pose(const Joints& a, const Joints& b);

using TcpPoseFunction = std::function<Joints(const Joints& q_rad)>;

}  // namespace labmm::drivers::sim
