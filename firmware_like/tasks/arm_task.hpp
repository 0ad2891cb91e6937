#pragma once
// The arm task (500 Hz, core 0): steps the UR driver with the release time, publishes the arm
// state and the driver's events (counted on arm_events, for the mission), and turns the mission's
// arm command into a servoj setpoint every cycle:
//   kHold       keep the commanded joints;
//   kCartesian  move the flange toward a target pose, its velocity and angular velocity ramped
//               as vectors (speed and acceleration limited: a straight line to a fixed goal, a
//               smooth turn when a followed goal moves), each 2 ms step solved by IK on the
//               branch nearest to the previous setpoint (core/robot IkTracker: a branch flip or
//               a jump is refused, not sent); a moving target simply keeps updating the goal;
//   kJointPath  through the planner's waypoints in joint space, all joints arriving together,
//               at rest at every corner of the path.
// The emulated controller's servoj is a stiff proportional loop under a 40 rad/s² joint
// acceleration limit; a setpoint whose velocity jumps (a Cartesian goal moved sideways, a path
// corner taken at speed) saturates it and the wrist rings at ±0.2 rad for seconds. So no
// setpoint here changes a joint's velocity faster than the ramps' accelerations.
// Every (re)arm of the driver restarts the setpoint from the actual joints (no snap-back).
// Allocation-free after construction.
#include <cstdint>

#include "labmm/core/robot/branch_selection.hpp"
#include "labmm/core/robot/dh_model.hpp"
#include "labmm/core/robot/inverse_kinematics.hpp"
#include "labmm/core/runtime/cyclic_task.hpp"
#include "labmm/core/runtime/latest.hpp"
#include "labmm/core/runtime/latest_reader.hpp"
#include "labmm/core/runtime/latest_writer.hpp"
#include "labmm/core/runtime/messages/arm_msgs.hpp"
#include "labmm/core/runtime/messages/mission_msgs.hpp"
#include "labmm/drivers/ur/ur_driver.hpp"

namespace labmm::firmware {

using ArmStateTopic = core::runtime::Latest<core::runtime::ArmStateMsg>;
using ArmCommandTopic = core::runtime::Latest<core::runtime::ArmCommandMsg>;
using ArmProgressTopic = core::runtime::Latest<core::runtime::ArmProgressMsg>;
using ArmEventsTopic = core::runtime::Latest<core::runtime::ArmEventsMsg>;

struct ArmTaskLimits {
  double accel_mps2 = 0.5;          // Cartesian ramp
  double joint_accel_rad_s2 = 3.0;  // joint-path ramp (the controller's limit: 40)
  double guard_accel_rad_s2 = 8.0;  // any setpoint, any joint (command changes mid-motion)
  double ik_max_step_rad = 0.006;   // per 2 ms step (3 rad/s): more is a flip or a singularity
  double reached_m = 2e-4;
  double reached_rad = 2e-3;
  double settle_rad = 5e-3;  // actual joints within this of the setpoint
};

class ArmTask final : public core::runtime::CyclicTask {
 public:
  ArmTask(drivers::ur::UrDriver& driver, const core::robot::ArmModel& model,
          const ArmCommandTopic& arm_command, ArmStateTopic& arm_state,
          ArmProgressTopic& arm_progress, ArmEventsTopic& arm_events, ArmTaskLimits limits = {});

  void step(const core::runtime::Tick& tick) override;

 private:
  void start_command(const core::runtime::ArmCommandMsg& cmd);
  void cartesian_step(double dt_s);
  void joint_path_step(double dt_s);

  drivers::ur::UrDriver& driver_;
  const core::robot::ArmModel& model_;
  core::runtime::LatestReader<core::runtime::ArmCommandMsg> arm_command_;
  core::runtime::LatestWriter<core::runtime::ArmStateMsg> arm_state_;
  core::runtime::LatestWriter<core::runtime::ArmProgressMsg> arm_progress_;
  core::runtime::LatestWriter<core::runtime::ArmEventsMsg> arm_events_;
  core::runtime::ArmEventsMsg events_{};  // counted since start, published on a new event
  ArmTaskLimits limits_;
  core::robot::IkTracker tracker_;

  core::runtime::ArmCommandMsg cmd_{};
  core::robot::Joints q_cmd_ = core::robot::Joints::Zero();
  core::robot::Joints q_prev_ = core::robot::Joints::Zero();  // the setpoint sent last cycle
  core::robot::Joints qd_cmd_ = core::robot::Joints::Zero();  // and its velocity
  bool have_q_ = false;
  std::uint32_t resume_count_ = 0;
  // A path corner whose per-joint velocity jump (at unit path speed) exceeds this is passed at
  // rest; below it the ramp's acceleration covers the turn.
  static constexpr double kCornerJump = 0.05;

  double speed_ = 0.0;  // along the current joint path (rad/s of the fastest joint)
  Eigen::Vector3d v_mps_ = Eigen::Vector3d::Zero();    // Cartesian: flange velocity
  Eigen::Vector3d w_radps_ = Eigen::Vector3d::Zero();  // and angular velocity (base frame)
  std::size_t waypoint_ = 0;
  bool reached_ = false;
  bool ik_failed_ = false;
  std::uint32_t ik_failures_ = 0;
};

}  // namespace labmm::firmware
