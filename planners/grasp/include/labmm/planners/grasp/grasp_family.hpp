#pragma once
// A canonical grasp and its family of equivalent grasps.
//
// The canonical grasp is the source's T_g: the TCP pose in the object frame, recorded from one
// demonstration (T_g = T_o⁻¹ · T_b, object pose T_o and gripper pose T_b in the same frame) or
// defined (approach against the object normal, its z axis). It is adapted to a newly detected
// object pose as T_g' = T_o' · T_g.
//
// The family adds the freedom a grasp really has, searched by the selector:
//   yaw    about the object normal through the object origin. A two-jaw grasp of a symmetric
//          object is π-periodic: yaw and yaw + π put the jaws on the same contacts (the copies);
//          yaw_half_range_rad bounds the yaw around each copy (≥ period/2: any yaw);
//   offset along the approach axis (how deep the fingers go), within [offset_min, offset_max];
//   tilt   of the approach axis about the TCP, Rx(tilt_x)·Ry(tilt_y) in the tool frame, within a
//          cone: the angle between the tilted and the canonical approach ≤ tilt_tolerance_rad.
// A grasp pose is T_o · Rz(yaw) · T_g · Rx(tilt_x) · Ry(tilt_y) · Tz(offset).
#include <numbers>

#include "labmm/core/robot/types.hpp"

namespace labmm::planners::grasp {

using core::robot::Pose;

struct GraspParams {
  double yaw_rad = 0.0;
  double offset_m = 0.0;
  double tilt_x_rad = 0.0;
  double tilt_y_rad = 0.0;
};

struct GraspFamily {
  Pose T_object_tcp = Pose::Identity();  // T_g
  double opening_m = 0.05;               // finger opening before closing (Hand-E stroke 0..0.05)
  double stand_off_m = 0.10;             // pre-grasp distance back along the approach
  double yaw_period_rad = std::numbers::pi;          // 2π: no symmetry
  double yaw_half_range_rad = std::numbers::pi / 2;  // around each copy
  double offset_min_m = -0.01;
  double offset_max_m = 0.01;
  double tilt_tolerance_rad = 0.26;  // about 15°

  // Number of symmetry copies about the normal: round(2π / period), at least 1.
  int copies() const;
  // True when the yaw can take any value (the ranges around the copies touch).
  bool yaw_continuous() const;
  // True when the TCP lies on the object normal and the approach is along it: then a yaw copy
  // only turns the tool about its own axis (the arm differs in θ6 alone).
  bool axial() const;
};

// T_g = T_o⁻¹ · T_b from a demonstration; the family's other fields keep their defaults.
GraspFamily record_grasp(const Pose& T_base_object, const Pose& T_base_tcp);

// A defined grasp: approach against the object normal (the tool's z axis = -z of the object, whose
// origin lies on the detected face), the TCP depth_m beyond the face along the approach (into
// the object; negative: above it), the jaws closing along the object's x axis (tool x = object x:
// in planners/collision's Hand-E model the fingers move along the flange's x axis).
GraspFamily define_grasp(double depth_m, double opening_m, double stand_off_m);

// T_g' = T_o' · T_g: the canonical grasp carried to a new object pose.
Pose adapt_grasp(const Pose& T_base_object, const Pose& T_object_tcp);

// The TCP pose of the family member with these parameters.
Pose grasp_pose(const GraspFamily& family, const Pose& T_base_object, const GraspParams& p);

// The pre-grasp pose: the grasp pose backed off by stand_off_m along the approach (tool -z).
Pose pre_grasp_pose(const GraspFamily& family, const Pose& T_base_tcp);

// Angle between the tilted and the canonical approach axis: acos(cos tilt_x · cos tilt_y).
double tilt_angle_rad(const GraspParams& p);

// True when the parameters lie within the family's ranges (yaw measured from the nearest copy).
bool params_within(const GraspFamily& family, const GraspParams& p, double slack = 1e-9);

// Distance of yaw from the nearest copy k·period, in (-period/2, period/2].
double yaw_from_copy_rad(const GraspFamily& family, double yaw_rad);

}  // namespace labmm::planners::grasp
