#pragma once
// What the mission is told: where the workstation is, how it observes, follows and grasps, and
// its time limits. Defaults fit the lab scene of planners/collision (table top at z = 0.30 m in
// the arm's DH base frame, x 0.50..1.20 m) and the default simulated cell.
#include <array>
#include <cstdint>

namespace labmm::firmware {

struct MissionOptions {
  // Base: the workstation pose in the odometry frame (where the base starts is the origin; the
  // lab scene below assumes the base stands at the workstation).
  double workstation_x_m = 0.0;
  double workstation_y_m = 0.0;
  double workstation_yaw_rad = 0.0;
  bool drive_base = true;  // false: the base is already at the workstation
  // The workstation in the frame of planners/collision's lab scene (whose origin is the base
  // pose the scene was drawn for): the planning scene is moved into the arm's DH frame there.
  double scene_base_x_m = 0.0;
  double scene_base_y_m = 0.0;

  // Arm: the observation posture looks at this point of the table (DH base frame) from
  // observe_stand_off_m, elevated by view_elevation_rad on the base side (mission/camera_view.hpp),
  // on the IK branch nearest to observe_branch_q_rad (elbow up, wrist down).
  std::array<double, 3> observe_target_m = {0.55, -0.03, 0.33};  // (scene base at the origin)
  double observe_stand_off_m = 0.45;
  double view_elevation_rad = 0.96;  // 55°
  std::array<double, 6> observe_branch_q_rad = {0.0, -1.571, 1.571, -1.571, -1.571, 0.0};
  double stand_off_m = 0.35;  // camera-to-object distance while following (same elevation)
  double follow_speed_mps = 0.15;
  // Speeds as a careful UR5e user runs a pick beside a table: free-space joint moves at 1.2 rad/s
  // (the pendant's default is 1.05, the joints' limit 3.14), the last 10 cm straight in at
  // 8 cm/s, the lift at 10 cm/s and the retreat, with the book held, at 15 cm/s (all under the
  // arm task's 0.5 m/s² ramp, 0.05 g on the grip).
  double approach_speed_mps = 0.08;
  double lift_speed_mps = 0.10;
  double retreat_speed_mps = 0.15;
  double joint_speed_rad_s = 1.2;

  // Perception gates.
  int confirm_frames = 3;           // consecutive detections before tracking
  double still_speed_mps = 0.004;   // "still": filtered speed below this ...
  double still_time_s = 0.8;        // ... for this long
  double moved_speed_mps = 0.02;    // while choosing a grasp: moving again means follow again
  double follow_settled_m = 0.002;  // the flange this near its follow goal: settled over it
  double follow_settled_rad = 0.01;
  double lost_time_s = 0.5;     // no detection this long while tracking: lost
  double lost_timeout_s = 4.0;  // lost this long: the mission ends (lost_object)
  // Searching this long from the workstation without a detection: the object is not there (the
  // mission ends, lost_object). A simulated trial uses 4 s (the book is seen within 0.2 s when it
  // is in view); on the robot a person may still be placing it.
  double search_timeout_s = 15.0;

  // Grasp: an edge grasp. The book lies on the table with its near edge over the table's front
  // edge; the fingers come in horizontally from the robot's side (approach along the object's
  // +y, into its -y edge) and close across its thickness. The TCP sits grasp_edge_depth_m inside
  // the edge, at half the thickness below the cover.
  double object_thickness_m = 0.03;
  // A yaw off square to the edge swings the gripper body's corner (3.5 cm from the axis) toward
  // the edge; ±0.1 rad keeps that under 4 mm.
  // 2 cm: deep enough for the closing line (12 mm behind the tips) to meet the book, and the
  // gripper body 2.5 cm clear of its edge (3 cm touched it in the Bullet world: protective stop).
  double grasp_edge_depth_m = 0.02;
  double grasp_yaw_half_range_rad = 0.1;  // about the normal: square to the edge (see below)
  // A tilted approach moves the closing line's mid-point off the book's mid-plane (by
  // ~depth·tilt); the coupled fingers must meet the book centred, so the approach stays level.
  double grasp_tilt_tolerance_rad = 0.01;
  double grasp_offset_range_m = 0.005;  // along the approach, ±
  double grasp_opening_m = 0.05;
  double pre_grasp_m = 0.10;
  double gripper_speed_mps = 0.1;
  double gripper_force_n = 60.0;
  double lift_m = 0.08;
  double hold_s = 2.0;

  double timeout_s = 60.0;  // the whole mission
  std::uint64_t seed = 1;   // grasp selection and planning
};

}  // namespace labmm::firmware
