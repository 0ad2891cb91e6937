#pragma once
// Where the link frames come from: the robot model's forward kinematics behind an interface, so
// the collision model does not care which DH table (nominal, calibrated, UR5 or UR5e) is used.
#include "labmm/planners/collision/types.hpp"

namespace labmm::planners::collision {

class LinkFrameSource {
 public:
  virtual ~LinkFrameSource() = default;
  // frames[i] = T_world_frame_i for joint angles q (allocation-free).
  virtual void link_frames(const JointVector& q_rad, LinkFrames& frames) const = 0;
};

}  // namespace labmm::planners::collision
