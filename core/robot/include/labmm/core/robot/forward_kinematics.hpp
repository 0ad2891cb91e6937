#pragma once
// Forward kinematics of a DH model. Allocation-free; every function is exact for any DH table
// (nominal or calibrated).
#include <array>

#include "labmm/core/robot/dh_model.hpp"
#include "labmm/core/robot/types.hpp"

namespace labmm::core::robot {

// T_dhbase_flange(q).
Pose fk_flange(const ArmModel& model, const Joints& q_rad);

// Every link frame: frames[i] = T_dhbase_frame_i for i = 0..6 (frames[0] is the identity,
// frames[6] the flange). Used by the Jacobian, the link capsules and the collision model.
using LinkFrames = std::array<Pose, kDof + 1>;
void fk_all_links(const ArmModel& model, const Joints& q_rad, LinkFrames& frames);

}  // namespace labmm::core::robot
