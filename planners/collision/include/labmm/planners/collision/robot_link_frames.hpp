#pragma once
// core/robot's forward kinematics as the collision model's LinkFrameSource.
#include "labmm/core/robot/dh_model.hpp"
#include "labmm/core/robot/forward_kinematics.hpp"
#include "labmm/planners/collision/link_frame_source.hpp"

namespace labmm::planners::collision {

class RobotLinkFrames final : public LinkFrameSource {
 public:
  explicit RobotLinkFrames(const core::robot::ArmModel& model) : model_(model) {}

  void link_frames(const JointVector& q_rad, LinkFrames& frames) const override {
    core::robot::fk_all_links(model_, q_rad, frames);
  }

  const core::robot::ArmModel& model() const { return model_; }

 private:
  core::robot::ArmModel model_;
};

}  // namespace labmm::planners::collision
