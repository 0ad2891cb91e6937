#include "tasks/arm_task.hpp"

#include <algorithm>
#include <cmath>

#include "labmm/core/robot/forward_kinematics.hpp"
#include "labmm/core/robot/jacobian.hpp"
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
                 ArmProgressTopic& arm_progress, ArmEventsTopic& arm_events, ArmTaskLimits limits)
    : driver_(driver),
      model_(model),
      arm_command_(arm_command),
      arm_state_(arm_state, "arm"),
      arm_progress_(arm_progress, "arm"),
      arm_events_(arm_events, "arm"),
      limits_(limits),
      tracker_(model, robot::Joints::Zero(), limits.ik_max_step_rad) {}

void ArmTask::start_command(const rt::ArmCommandMsg& cmd) {
  // A Cartesian command that follows another keeps its velocity (the ramps take it from there);
  // a joint path starts from rest, as the motion before it ends at rest.
  const bool keep_velocity =
      cmd.mode == rt::ArmCommandMode::kCartesian && cmd_.mode == rt::ArmCommandMode::kCartesian;
  if (cmd.mode == rt::ArmCommandMode::kCartesian && !keep_velocity) {
    // Taking over a motion in progress (a joint path interrupted by a follow): the ramps start
    // from the flange's present velocity, not from rest.
    const robot::Jacobian J = robot::jacobian_base(model_, q_cmd_);
    const Eigen::Matrix<double, 6, 1> twist = J * qd_cmd_;
    v_mps_ = twist.head<3>();
    w_radps_ = twist.tail<3>();
  }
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

// The velocity that heads for a goal `error` away: along it, as fast as the ramp allows (and no
// further than one step), reached from the current velocity within accel·dt. A vector ramp,
// so a goal that moves sideways (following) turns the velocity smoothly instead of in one step.
static Eigen::Vector3d vector_ramp(const Eigen::Vector3d& velocity, const Eigen::Vector3d& error,
                                   double vmax, double accel, double dt_s) {
  const double d = error.norm();
  Eigen::Vector3d want = Eigen::Vector3d::Zero();
  if (d > 1e-12) {
    want = error / d * std::min({vmax, std::sqrt(2.0 * accel * d), d / dt_s});
  }
  Eigen::Vector3d dv = want - velocity;
  const double dv_max = accel * dt_s;
  if (dv.norm() > dv_max) dv *= dv_max / dv.norm();
  return velocity + dv;
}

void ArmTask::cartesian_step(double dt_s) {
  const robot::Pose current = robot::fk_flange(model_, q_cmd_);
  const robot::Pose target = from_row_major(cmd_.T_base_flange);
  const Eigen::Vector3d dp = target.translation() - current.translation();
  // The rotation still to go, as a rotation vector in the base frame.
  const Eigen::AngleAxisd dr(target.linear() * current.linear().transpose());
  const Eigen::Vector3d dw = dr.angle() * dr.axis();
  const double dist = dp.norm();
  const double angle = std::abs(dr.angle());
  const double rot_accel =
      limits_.accel_mps2 * cmd_.max_rot_rad_s / std::max(cmd_.max_speed_mps, 1e-6);
  if (dist < limits_.reached_m && angle < limits_.reached_rad &&
      v_mps_.norm() < limits_.accel_mps2 * dt_s && w_radps_.norm() < rot_accel * dt_s) {
    reached_ = true;
    v_mps_.setZero();
    w_radps_.setZero();
    return;
  }
  reached_ = false;
  // Translation and rotation each ramp as vectors (the rotation's acceleration in proportion to
  // its speed limit, so a pure turn takes as long as a pure move of the same normalised size).
  v_mps_ = vector_ramp(v_mps_, dp, cmd_.max_speed_mps, limits_.accel_mps2, dt_s);
  w_radps_ = vector_ramp(w_radps_, dw, cmd_.max_rot_rad_s, rot_accel, dt_s);
  robot::Pose next = robot::Pose::Identity();
  next.translation() = current.translation() + v_mps_ * dt_s;
  const double turn = w_radps_.norm() * dt_s;
  next.linear() = current.linear();
  if (turn > 1e-15) {
    next.linear() =
        Eigen::AngleAxisd(turn, w_radps_.normalized()).toRotationMatrix() * current.linear();
  }
  tracker_.reset(q_cmd_);
  if (tracker_.update(next) == robot::IkTracker::Result::kOk) {
    q_cmd_ = tracker_.q();
    ik_failed_ = false;
  } else {
    if (!ik_failed_) ++ik_failures_;
    ik_failed_ = true;
    v_mps_.setZero();
    w_radps_.setZero();
  }
}

void ArmTask::joint_path_step(double dt_s) {
  const std::size_t n = std::min<std::size_t>(cmd_.waypoint_count, cmd_.waypoints.size());
  if (n == 0 || waypoint_ >= n) {
    reached_ = true;
    return;
  }
  // The path is straight between waypoints, so the joints' velocities jump where it turns; the
  // speed ramps down to stop at the next turn (and at the end), so every corner is passed at
  // rest and no joint ever sees more than the ramp's acceleration. A waypoint where the path
  // goes on in nearly the same direction is not a turn.
  double remaining = 0.0;
  for (std::size_t w = waypoint_; w < n; ++w) {
    const robot::Joints from = w == waypoint_ ? q_cmd_ : to_joints(cmd_.waypoints[w - 1]);
    const robot::Joints seg = to_joints(cmd_.waypoints[w]) - from;
    remaining += seg.cwiseAbs().maxCoeff();
    if (w + 1 < n) {
      const robot::Joints next = to_joints(cmd_.waypoints[w + 1]) - to_joints(cmd_.waypoints[w]);
      const double a = seg.cwiseAbs().maxCoeff(), b = next.cwiseAbs().maxCoeff();
      // The jump of the per-joint velocity at unit (max-norm) path speed.
      if (a > 1e-9 && b > 1e-9 && (seg / a - next / b).cwiseAbs().maxCoeff() > kCornerJump) break;
    }
  }
  speed_ = ramp(speed_, remaining, cmd_.max_joint_speed_rad_s, limits_.joint_accel_rad_s2, dt_s);
  double budget = speed_ * dt_s;  // joint-space distance we may travel this step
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
  bool new_events = false;
  while (driver_.pop_event(ev)) {
    new_events = true;
    ++events_.events;
    switch (ev.kind) {
      case rt::ArmEventKind::kDisconnected:
        ++events_.disconnects;
        break;
      case rt::ArmEventKind::kProgramStopped:
        ++events_.program_stops;
        break;
      case rt::ArmEventKind::kProtectiveStop:
        ++events_.protective_stops;
        break;
      case rt::ArmEventKind::kEmergencyStop:
        ++events_.emergency_stops;
        break;
      default:
        break;
    }
    events_.last = ev;
  }
  if (new_events) {
    events_.stamp_ns = tick.release_ns;
    arm_events_.publish(tick, events_);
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
    v_mps_.setZero();
    w_radps_.setZero();
    qd_cmd_.setZero();
    q_prev_ = q_cmd_;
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
    v_mps_.setZero();
    w_radps_.setZero();
    qd_cmd_.setZero();
    q_prev_ = q_cmd_;
  }
  // Whatever the mode did, no joint's setpoint velocity changes faster than guard_accel: a
  // command that replaces a motion in progress (hold, a new path) decelerates it instead of
  // stopping it in one step (docs/mission.md: the servo's limit cycle).
  if (have_q_) {
    bool guarded = false;
    for (int j = 0; j < 6; ++j) {
      const double want = (q_cmd_[j] - q_prev_[j]) / dt_s;
      const double dv = limits_.guard_accel_rad_s2 * dt_s;
      const double v = std::clamp(want, qd_cmd_[j] - dv, qd_cmd_[j] + dv);
      if (v != want) guarded = true;
      q_cmd_[j] = q_prev_[j] + v * dt_s;
      qd_cmd_[j] = v;
    }
    if (guarded) reached_ = false;
  }
  q_prev_ = q_cmd_;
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
