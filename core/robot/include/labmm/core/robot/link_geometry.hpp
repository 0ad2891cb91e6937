#pragma once
// Link geometry for the collision model: one capsule (segment + radius) per physical link,
// placed from the DH frames. The DH chain puts joints 2-4 in one plane; the real links sit at
// offsets along the joint-2 axis (the upper arm at the shoulder offset, the forearm at shoulder
// minus elbow offset, the wrist at d4), which the capsules reproduce. Radii are the rough figures
// of shared/specs/robot_facts.md; planners/collision turns these into FCL capsules.
#include <array>
#include <cstdint>

#include "labmm/core/robot/dh_model.hpp"
#include "labmm/core/robot/frames.hpp"
#include "labmm/core/robot/types.hpp"

namespace labmm::core::robot {

struct Capsule {
  Eigen::Vector3d p0_m = Eigen::Vector3d::Zero();  // segment ends, DH base frame
  Eigen::Vector3d p1_m = Eigen::Vector3d::Zero();
  double radius_m = 0.0;
  std::uint8_t link = 0;  // the DH link frame that carries it (0 = base, 6 = flange)
};

enum class CapsuleId : std::uint8_t {
  kBase,      // joint-1 housing, frame 0
  kShoulder,  // joint-2 housing along the joint-2 axis
  kUpperArm,  // a2, at the shoulder offset
  kElbow,     // joint-3 housing
  kForearm,   // a3, at the forearm offset
  kWrist1,    // up to joint 4's origin (d4)
  kWrist2,    // d5
  kWrist3,    // d6, up to the flange
  kTool,      // flange to TCP (the gripper)
};
inline constexpr int kCapsuleCount = 9;
using ArmCapsules = std::array<Capsule, kCapsuleCount>;

struct LinkGeometry {
  double shoulder_offset_m = 0.138;  // upper arm along the joint-2 axis (UR5e)
  double forearm_offset_m = 0.007;   // forearm: shoulder offset minus elbow offset (0.138 - 0.131)
  double base_radius_m = 0.075;
  double upper_arm_radius_m = 0.060;
  double forearm_radius_m = 0.050;
  double wrist_radius_m = 0.045;
  double tool_radius_m = 0.045;  // Hand-E body, rough
};

// Offsets for the named model ("ur5": 0.13585 and 0.01615), UR5e's otherwise.
LinkGeometry link_geometry_for(const ArmModel& model);

void arm_capsules(const ArmModel& model, const LinkGeometry& geometry, const ArmFrames& frames,
                  const Joints& q_rad, ArmCapsules& out);

}  // namespace labmm::core::robot
