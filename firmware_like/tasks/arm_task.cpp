#include "tasks/arm_task.hpp"

#include <algorithm>
#include <cmath>

#include "labmm/core/robot/forward_kinematics.hpp"
#include "mission/pose_codec.hpp"

namespace labmm::firmware {

namespace rt = core::runtime;
namespace robot = core::robot;
using mission::from_row_major;
using mission::to_array;
using mission::to_joints;
using mission::to_row_major;

ArmTask::ArmTask(drivers::ur::UrDriver& driver, const robot::ArmModel& model,
                 const ArmCommandTopic& arm_command, ArmStateTopic& arm_state,
                 ArmProgressTopic& arm_progress, ArmTaskLimits limits)
    : driver_(driver),
      model_(model),
      arm_command_(arm_command),
      arm_state_(arm_state, "arm"),
      arm_progress_(arm_progress, "arm"),
      limits_(limits),
      tracker_(model, robot::Joints::Zero(), limits.ik_max_step_rad) {}

void ArmTask::start_command(const rt::ArmCommandMsg& cmd) {
  cmd_ = cmd;
  speed_ = 0.0;
  waypoint_ = 0;
  reached_ = false;
  ik_failed_ = false;
}

// The speed along a motion with `remaining` to go: ramp up by accel, down so as to stop at the
// goal (v² = 2·a·d), never above vmax.
static double ramp(double speed, double remaining, double vmax, double accel, double dt_s) {
  const double stop = std::sqrt(2.0 * accel * std::max(remaining, 0.0));
  return std::min({speed + accel * dt_s, vmax, stop});
}

void ArmTask::cartesian_step(double dt_s) {
  const robot::Pose current = robot::fk_flange(model_, q_cmd_);
  const robot::Pose target = from_row_major(cmd_.T_base_flange);
  const Eigen::Vector3d dp = target.translation() - current.translation();
  const Eigen::AngleAxisd dr(current.linear().transpose() * target.linear());
  const double dist = dp.norm();
  const double angle = std::abs(dr.angle());
  if (dist < limits_.reached_m && angle < limits_.reached_rad) {
    reached_ = true;
    speed_ = 0.0;
    return;
  }
  reached_ = false;
  // One normalised progress along both: the slower of the two sets the pace.
  const double rot_scale = cmd_.max_speed_mps / std::max(cmd_.max_rot_rad_s, 1e-6);
  const double remaining = std::max(dist, angle * rot_scale);
  speed_ = ramp(speed_, remaining, cmd_.max_speed_mps, limits_.accel_mps2, dt_s);
  const double s = std::min(1.0, speed_ * dt_s / std::max(remaining, 1e-12));
  robot::Pose next = robot::Pose::Identity();
  next.translation() = current.translation() + s * dp;
  next.linear() =
      current.linear() * Eigen::AngleAxisd(s * dr.angle(), dr.axis()).toRotationMatrix();
  tracker_.reset(q_cmd_);
  if (tracker_.update(next) == robot::IkTracker::Result::kOk) {
    q_cmd_ = tracker_.q();
    ik_failed_ = false;
  } else {
    if (!ik_failed_) ++ik_failures_;
    ik_failed_ = true;
    speed_ = 0.0;
  }
}

void ArmTask::joint_path_step(double dt_s) {
  const std::size_t n = std::min<std::size_t>(cmd_.waypoint_count, cmd_.waypoints.size());
  if (n == 0 || waypoint_ >= n) {
    reached_ = true;
    return;
  }
  double budget = 0.0;  // joint-space distance we may travel this step
  double remaining_total = 0.0;
  for (std::size_t w = waypoint_; w < n; ++w) {
    const robot::Joints from = w == waypoint_ ? q_cmd_ : to_joints(cmd_.waypoints[w - 1]);
    remaining_total += (to_joints(cmd_.waypoints[w]) - from).cwiseAbs().maxCoeff();
  }
  speed_ =
      ramp(speed_, remaining_total, cmd_.max_joint_speed_rad_s, limits_.joint_accel_rad_s2, dt_s);
  budget = speed_ * dt_s;
  while (waypoint_ < n) {
    const robot::Joints goal = to_joints(cmd_.waypoints[waypoint_]);
    const robot::Joints d = goal - q_cmd_;
    const double len = d.cwiseAbs().maxCoeff();  // the slowest joint sets the pace
    if (len <= budget) {
      q_cmd_ = goal;
      budget -= len;
      ++waypoint_;
      continue;
    }
    q_cmd_ += d * (budget / len);
    break;
  }
  reached_ = waypoint_ >= n;
}

void ArmTask::step(const rt::Tick& tick) {
  driver_.step(tick.release_ns);
  const rt::ArmStateMsg& st = driver_.state();
  arm_state_.publish(tick, st);
  rt::ArmEventMsg ev;
  while (driver_.pop_event(ev)) {
  }

  rt::ArmCommandMsg cmd;
  if (arm_command_.read(tick, cmd)) {
    if (cmd.seq != cmd_.seq) {
      start_command(cmd);
    } else if (cmd.mode == rt::ArmCommandMode::kCartesian) {
      cmd_.T_base_flange = cmd.T_base_flange;  // following: the same motion, a moved goal
    }
  }

  const bool controlling = st.control_connected && st.rtde_connected;
  if (!controlling || st.resume_count != resume_count_ || !have_q_) {
    // Not streaming, or (re)armed: the setpoint restarts from where the arm is.
    q_cmd_ = to_joints(st.q_rad);
    have_q_ = st.rtde_connected;
    resume_count_ = st.resume_count;
    speed_ = 0.0;
  }
  const double dt_s = static_cast<double>(tick.period_ns) * 1e-9;
  if (controlling && st.safety_mode == rt::ArmSafetyMode::kNormal) {
    switch (cmd_.mode) {
      case rt::ArmCommandMode::kHold:
        reached_ = true;
        break;
      case rt::ArmCommandMode::kCartesian:
        cartesian_step(dt_s);
        break;
      case rt::ArmCommandMode::kJointPath:
        joint_path_step(dt_s);
        break;
    }
  } else {
    q_cmd_ = to_joints(st.q_rad);
    speed_ = 0.0;
  }
  rt::ArmSetpointMsg sp;
  sp.stamp_ns = tick.release_ns;
  sp.mode = controlling ? rt::ArmControlMode::kServoj : rt::ArmControlMode::kIdle;
  sp.resume_count = st.resume_count;
  sp.q_rad = to_array(q_cmd_);
  driver_.set_setpoint(sp);

  rt::ArmProgressMsg p;
  p.stamp_ns = tick.release_ns;
  p.seq = cmd_.seq;
  p.controlling = controlling;
  // Reached: the setpoint is at the goal and the arm has caught up with it.
  p.reached = reached_ && controlling &&
              (to_joints(st.q_rad) - q_cmd_).cwiseAbs().maxCoeff() < limits_.settle_rad;
  p.ik_failed = ik_failed_;
  p.ik_failures = ik_failures_;
  p.q_cmd_rad = sp.q_rad;
  p.T_base_flange = to_row_major(robot::fk_flange(model_, to_joints(st.q_rad)));
  arm_progress_.publish(tick, p);
}

}  // namespace labmm::firmware
