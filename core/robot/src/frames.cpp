#include "labmm/core/robot/frames.hpp"

#include <numbers>

#include "labmm/core/robot/forward_kinematics.hpp"

namespace labmm::core::robot {

std::optional<Frame> frame_by_name(std::string_view name) {
  if (name == "dh_base") return Frame::kDhBase;
  if (name == "base_link") return Frame::kBaseLink;
  if (name == "flange") return Frame::kFlange;
  if (name == "tcp") return Frame::kTcp;
  if (name == "camera") return Frame::kCamera;
  return std::nullopt;
}

Pose T_dhbase_baselink() {
  // Exact zeros and ±1 rather than cos(π): the frames are related by a half turn.
  Pose T = Pose::Identity();
  T.linear() << -1.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, 1.0;
  return T;
}

Pose fk_frame(const ArmModel& model, const ArmFrames& frames, const Joints& q, Frame frame) {
  switch (frame) {
    case Frame::kDhBase:
      return Pose::Identity();
    case Frame::kBaseLink:
      return T_dhbase_baselink();
    case Frame::kFlange:
      return fk_flange(model, q);
    case Frame::kTcp:
      return fk_flange(model, q) * frames.T_flange_tcp;
    case Frame::kCamera:
      return fk_flange(model, q) * frames.T_flange_camera;
  }
  return fk_flange(model, q);
}

Pose flange_target_for(const ArmFrames& frames, const Pose& T_dhbase_frame, Frame frame) {
  switch (frame) {
    case Frame::kTcp:
      return T_dhbase_frame * frames.T_flange_tcp.inverse();
    case Frame::kCamera:
      return T_dhbase_frame * frames.T_flange_camera.inverse();
    default:
      return T_dhbase_frame;
  }
}

Pose T_world_base(const BasePose2d& base) {
  Pose T = Pose::Identity();
  T.linear() = Eigen::AngleAxisd(base.yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() << base.x_m, base.y_m, 0.0;
  return T;
}

Pose fk_world(const ArmModel& model, const ArmFrames& frames, const BasePose2d& base,
              const Joints& q, Frame frame) {
  return T_world_base(base) * frames.T_base_mount * fk_frame(model, frames, q, frame);
}

}  // namespace labmm::core::robot
