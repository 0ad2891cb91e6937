#pragma once
// The nominal DH parameters of the UR5e / UR5 and a small forward kinematics for the emulator's
// actual_TCP_pose. It is injected (UrEmulatorConfig::tcp_pose) so the calibrated model of
// core/robot replaces it once that module lands; until then this is the function used.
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
// Flange pose in the base frame as UR reports it: x, y, z [m], rotation vector [rad].
Joints dh_forward_pose(const DhParameters& dh, const Joints& q_rad);

using TcpPoseFunction = std::function<Joints(const Joints& q_rad)>;

}  // namespace labmm::drivers::sim
