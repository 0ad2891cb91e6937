#include "labmm/core/robot/link_geometry.hpp"

#include "labmm/core/robot/forward_kinematics.hpp"

namespace labmm::core::robot {

LinkGeometry link_geometry_for(const ArmModel& model) {
  LinkGeometry g;
  if (model.name == "ur5") {
    g.shoulder_offset_m = 0.13585;
    g.forearm_offset_m = 0.13585 - 0.1197;
  }
  return g;
}

void arm_capsules(const ArmModel& model, const LinkGeometry& g, const ArmFrames& frames,
                  const Joints& q, ArmCapsules& out) {
  LinkFrames f;
  fk_all_links(model, q, f);
  const Eigen::Vector3d o0 = f[0].translation();
  const Eigen::Vector3d o1 = f[1].translation();
  const Eigen::Vector3d o2 = f[2].translation();
  const Eigen::Vector3d o3 = f[3].translation();
  const Eigen::Vector3d z1 = f[1].linear().col(2);  // joints 2, 3, 4 axes (parallel)
  const Eigen::Vector3d s = g.shoulder_offset_m * z1;
  const Eigen::Vector3d fo = g.forearm_offset_m * z1;
  auto set = [&out](CapsuleId id, const Eigen::Vector3d& a, const Eigen::Vector3d& b, double r,
                    int link) {
    Capsule& c = out[static_cast<std::size_t>(id)];
    c.p0_m = a;
    c.p1_m = b;
    c.radius_m = r;
    c.link = static_cast<std::uint8_t>(link);
  };
  set(CapsuleId::kBase, o0, o1, g.base_radius_m, 0);
  set(CapsuleId::kShoulder, o1, o1 + s, g.base_radius_m, 1);
  set(CapsuleId::kUpperArm, o1 + s, o2 + s, g.upper_arm_radius_m, 2);
  set(CapsuleId::kElbow, o2 + s, o2 + fo, g.upper_arm_radius_m, 2);
  set(CapsuleId::kForearm, o2 + fo, o3 + fo, g.forearm_radius_m, 3);
  set(CapsuleId::kWrist1, o3 + fo, f[4].translation(), g.wrist_radius_m, 4);
  set(CapsuleId::kWrist2, f[4].translation(), f[5].translation(), g.wrist_radius_m, 5);
  set(CapsuleId::kWrist3, f[5].translation(), f[6].translation(), g.wrist_radius_m, 6);
  set(CapsuleId::kTool, f[6].translation(), (f[6] * frames.T_flange_tcp).translation(),
      g.tool_radius_m, 6);
}

}  // namespace labmm::core::robot
