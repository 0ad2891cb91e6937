#pragma once
// The fields of every topic message, for the run hash (topic_log.hpp): a message is hashed field
// by field, so its padding bytes (indeterminate) never reach the hash. One visit_fields() per
// message type, fields in declaration order; a field added to a message must be added here
// (runtime_topic_log_test walks every list and refuses a gap in the layout that a forgotten field
// would leave).
#include "labmm/core/runtime/messages/arm_msgs.hpp"
#include "labmm/core/runtime/messages/base_msgs.hpp"
#include "labmm/core/runtime/messages/grasp_msgs.hpp"
#include "labmm/core/runtime/messages/gripper_msgs.hpp"
#include "labmm/core/runtime/messages/mission_msgs.hpp"
#include "labmm/core/runtime/messages/perception_msgs.hpp"
#include "labmm/core/runtime/messages/runtime_msgs.hpp"

namespace labmm::core::runtime {

template <typename F>
void visit_fields(const ArmStateMsg& m, F& f) {
  f(m.stamp_ns);
  f(m.controller_time_s);
  f(m.controller_cycle);
  f(m.q_rad);
  f(m.qd_rad_s);
  f(m.target_q_rad);
  f(m.tcp_pose);
  f(m.speed_scaling);
  f(m.robot_mode);
  f(m.safety_mode);
  f(m.rtde_connected);
  f(m.control_connected);
  f(m.program_running);
  f(m.resume_count);
  f(m.skipped_packages);
}

template <typename F>
void visit_fields(const ArmSetpointMsg& m, F& f) {
  f(m.stamp_ns);
  f(m.mode);
  f(m.resume_count);
  f(m.q_rad);
  f(m.qd_rad_s);
}

template <typename F>
void visit_fields(const ArmEventMsg& m, F& f) {
  f(m.stamp_ns);
  f(m.kind);
  f(m.value);
}

template <typename F>
void visit_fields(const BaseCommandMsg& m, F& f) {
  f(m.stamp_ns);
  f(m.vx_mps);
  f(m.vy_mps);
  f(m.omega_radps);
}

template <typename F>
void visit_fields(const ArmEventsMsg& m, F& f) {
  f(m.stamp_ns);
  f(m.events);
  f(m.disconnects);
  f(m.program_stops);
  f(m.protective_stops);
  f(m.emergency_stops);
  visit_fields(m.last, f);
}

template <typename F>
void visit_fields(const BaseSafetyMsg& m, F& f) {
  f(m.stamp_ns);
  f(m.estop_pressed);
  f(m.enable_requests);
}

template <typename F>
void visit_fields(const BaseStateMsg& m, F& f) {
  f(m.stamp_ns);
  f(m.mode);
  f(m.faults);
  f(m.setpoint_radps);
  f(m.wheel_speed_radps);
  f(m.wheel_position_rad);
  f(m.feedback_stamp_ns);
  f(m.current_a);
  f(m.bus_voltage_v);
  f(m.temperature_c);
  f(m.drive_fault_flags);
  f(m.saturation_scale);
  f(m.configurations);
  f(m.verify_failures);
  f(m.power_cycles);
  f(m.bus_offs);
  f(m.link_downs);
  f(m.stale_faults);
  f(m.watchdog_stops);
  f(m.tx_dropped);
  f(m.rx_frames);
}

template <typename F>
void visit_fields(const BaseOdometryMsg& m, F& f) {
  f(m.stamp_ns);
  f(m.x_m);
  f(m.y_m);
  f(m.yaw_rad);
  f(m.vx_mps);
  f(m.vy_mps);
  f(m.omega_radps);
}

template <typename F>
void visit_fields(const GraspChoiceMsg& m, F& f) {
  f(m.stamp_ns);
  f(m.object_stamp_ns);
  f(m.status);
  f(m.branch);
  f(m.kept_previous_branch);
  f(m.evaluations);
  f(m.T_base_tcp);
  f(m.T_base_pre_grasp);
  f(m.q_rad);
  f(m.opening_m);
  f(m.manipulability);
  f(m.min_singularity_factor);
  f(m.joint_limit_margin_rad);
  f(m.clearance_m);
  f(m.psi_rad);
  f(m.theta_rad);
  f(m.phi_rad);
}

template <typename F>
void visit_fields(const GripperStatusMsg& m, F& f) {
  f(m.stamp_ns);
  f(m.state);
  f(m.object);
  f(m.activated);
  f(m.holding);
  f(m.opening_m);
  f(m.requested_opening_m);
  f(m.current_a);
  f(m.fault_gflt);
  f(m.fault_kflt);
  f(m.recovery);
  f(m.command_seq);
  f(m.command_result);
  f(m.error);
  f(m.exchanges_ok);
  f(m.timeouts);
  f(m.crc_errors);
  f(m.io_errors);
  f(m.exceptions);
  f(m.retries);
}

template <typename F>
void visit_fields(const GripperCommandMsg& m, F& f) {
  f(m.stamp_ns);
  f(m.kind);
  f(m.opening_m);
  f(m.speed_mps);
  f(m.force_n);
}

template <typename F>
void visit_fields(const MissionEventMsg& m, F& f) {
  f(m.stamp_ns);
  f(m.state);
  f(m.previous);
  f(m.reason);
}

template <typename F>
void visit_fields(const MissionStatusMsg& m, F& f) {
  f(m.stamp_ns);
  f(m.state);
  f(m.reason);
  f(m.events);
  f(m.state_since_ns);
  f(m.object_speed_mps);
  f(m.lift_m);
  f(m.held_s);
}

template <typename F>
void visit_fields(const ArmCommandMsg& m, F& f) {
  f(m.stamp_ns);
  f(m.seq);
  f(m.mode);
  f(m.waypoint_count);
  f(m.T_base_flange);
  f(m.max_speed_mps);
  f(m.max_rot_rad_s);
  f(m.max_joint_speed_rad_s);
  f(m.waypoints);
}

template <typename F>
void visit_fields(const ArmProgressMsg& m, F& f) {
  f(m.stamp_ns);
  f(m.seq);
  f(m.controlling);
  f(m.reached);
  f(m.ik_failed);
  f(m.ik_failures);
  f(m.q_cmd_rad);
  f(m.T_base_flange);
}

template <typename F>
void visit_fields(const ObjectInBaseMsg& m, F& f) {
  f(m.stamp_ns);
  f(m.frame_sequence);
  f(m.detected);
  f(m.tracking);
  f(m.T_base_object);
  f(m.velocity_mps);
  f(m.speed_mps);
}

template <typename F>
void visit_fields(const PlanningRequestMsg& m, F& f) {
  f(m.stamp_ns);
  f(m.seq);
  f(m.kind);
  f(m.follow);
  f(m.T_base_object);
  f(m.q_start_rad);
  f(m.q_goal_rad);
}

template <typename F>
void visit_fields(const PlanResultMsg& m, F& f) {
  f(m.stamp_ns);
  f(m.seq);
  f(m.status);
  f(m.planner_status);
  f(m.waypoint_count);
  f(m.slices);
  f(m.length_rad);
  f(m.waypoints);
}

template <typename F>
void visit_fields(const GraspResultMsg& m, F& f) {
  f(m.stamp_ns);
  f(m.seq);
  f(m.status);
  f(m.slices);
  f(m.pre_grasp_q_rad);
  f(m.pre_grasp_ok);
}

template <typename F>
void visit_fields(const BaseGoalMsg& m, F& f) {
  f(m.stamp_ns);
  f(m.active);
  f(m.x_m);
  f(m.y_m);
  f(m.yaw_rad);
}

template <typename F>
void visit_fields(const BaseNavStatusMsg& m, F& f) {
  f(m.stamp_ns);
  f(m.arrived);
  f(m.distance_m);
  f(m.yaw_error_rad);
}

template <typename F>
void visit_fields(const OperatorMsg& m, F& f) {
  f(m.stamp_ns);
  f(m.abort);
  f(m.estop_pressed);
  f(m.enable_requests);
}

template <typename F>
void visit_fields(const ObjectPoseMsg& m, F& f) {
  f(m.stamp_ns);
  f(m.frame_sequence);
  f(m.state);
  f(m.detected);
  f(m.has_pose);
  f(m.pose_method);
  f(m.template_id);
  f(m.t_m);
  f(m.q_xyzw);
  f(m.rpy_deg);
  f(m.h_row_major);
  f(m.corners_px);
  f(m.inliers);
  f(m.confidence);
  f(m.latency_ns);
}

template <typename F>
void visit_fields(const TaskStatsEntry& m, F& f) {
  f(m.id);
  f(m.runs);
  f(m.overruns);
  f(m.deadline_misses);
  f(m.worst_response_ns);
  f(m.p99_response_ns);
  f(m.worst_exec_ns);
  f(m.worst_release_jitter_ns);
  f(m.p99_release_jitter_ns);
  f(m.worst_start_gap_ns);
  f(m.analysed_response_ns);
}

template <typename F>
void visit_fields(const ExecStatsMsg& m, F& f) {
  f(m.stamp_ns);
  f(m.frame);
  f(m.core);
  f(m.task_count);
  f(m.tasks);
}

}  // namespace labmm::core::runtime
