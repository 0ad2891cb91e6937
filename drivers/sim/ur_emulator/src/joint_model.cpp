#include "labmm/drivers/sim/ur_emulator/joint_model.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace labmm::drivers::sim {
namespace {
constexpr double kPowerOnDelayS = 0.2;  // the real arm takes seconds; tests want it short
constexpr double kBrakeReleaseDelayS = 0.2;
// Over-speed tolerance of the safety check: the commanded motion may exceed the limit by this
// factor (discretisation) before the safety system stops the arm.
constexpr double kOverSpeedFactor = 1.05;
}  // namespace

ArmLimits limits_of(ArmModel model) {
  ArmLimits l;
  constexpr double kPi = std::numbers::pi;
  for (std::size_t i = 0; i < 6; ++i) {
    l.q_min_rad[i] = -2.0 * kPi;
    l.q_max_rad[i] = 2.0 * kPi;
  }
  if (model == ArmModel::kUr5e) {
    l.qd_max_rad_s = {kPi, kPi, kPi, kPi, kPi, kPi};
    l.qdd_max_rad_s2 = {40.0, 40.0, 40.0, 40.0, 40.0, 40.0};
  } else {
    l.qd_max_rad_s = {kPi, kPi, kPi, kPi, kPi, kPi};
    l.qdd_max_rad_s2 = {15.0, 15.0, 15.0, 25.0, 25.0, 25.0};
  }
  return l;
}

JointModel::JointModel(ArmModel model, ArmPlant* plant)
    : limits_(limits_of(model)), plant_(plant ? plant : &ideal_) {
  q_ = {0.0, -1.57, 1.57, -1.57, -1.57, 0.0};
  target_q_ = q_;
  servo_target_ = q_;
}

void JointModel::power_on() {
  if (mode_ == RobotMode::kPowerOff) {
    mode_ = RobotMode::kPowerOn;
    transition_to_ = RobotMode::kIdle;
    transition_s_ = kPowerOnDelayS;
  }
}

void JointModel::power_off() {
  mode_ = RobotMode::kPowerOff;
  motion_ = Motion::kHold;
  qd_ = {};
  transition_s_ = 0.0;
}

void JointModel::brake_release() {
  if (mode_ == RobotMode::kPowerOff) {
    power_on();
  }
  transition_to_ = RobotMode::kRunning;
  transition_s_ = std::max(transition_s_, 0.0) + kBrakeReleaseDelayS;
}

bool JointModel::unlock_protective_stop() {
  if (safety_ != SafetyMode::kProtectiveStop) {
    return false;
  }
  safety_ = SafetyMode::kNormal;
  return true;
}

void JointModel::emergency_stop() {
  safety_ = SafetyMode::kRobotEmergencyStop;
  motion_ = Motion::kHold;
  qd_ = {};
  mode_ = RobotMode::kPowerOff;
}

void JointModel::release_emergency_stop() {
  if (safety_ == SafetyMode::kRobotEmergencyStop) {
    safety_ = SafetyMode::kNormal;
  }
}

void JointModel::servoj(const Joints& q_target, double lookahead_s, double gain) {
  if (!can_move()) {
    return;
  }
  servo_target_ = q_target;
  lookahead_s_ = std::clamp(lookahead_s, 0.03, 0.2);
  gain_ = std::clamp(gain, 100.0, 2000.0);
  motion_ = Motion::kServo;
}

void JointModel::speedj(const Joints& qd_target, double a) {
  if (!can_move()) {
    return;
  }
  target_qd_ = qd_target;
  accel_ = a;
  motion_ = Motion::kSpeed;
}

void JointModel::stopj(double a) {
  accel_ = a;
  motion_ = Motion::kStop;
}

void JointModel::protective_stop() {
  safety_ = SafetyMode::kProtectiveStop;
  motion_ = Motion::kStop;
  accel_ = 40.0;
  ++protective_stops_;
}

void JointModel::step(double dt) {
  if (transition_s_ > 0.0) {
    transition_s_ -= dt;
    if (transition_s_ <= 0.0) {
      mode_ = transition_to_;
    }
  }
  Joints qd_cmd{};
  switch (motion_) {
    case Motion::kHold:
      break;
    case Motion::kServo: {
      // servoj: proportional tracking whose time constant shrinks with the gain and grows with
      // the lookahead (lookahead 0.03 s, gain 2000 -> 4.5 ms). Stiff, as the real one is.
      const double tau = std::max(dt, lookahead_s_ * 300.0 / gain_);
      for (std::size_t i = 0; i < 6; ++i) {
        qd_cmd[i] = (servo_target_[i] - q_[i]) / tau;
      }
      for (std::size_t i = 0; i < 6; ++i) {
        if (std::abs(qd_cmd[i]) > limits_.qd_max_rad_s[i] * kOverSpeedFactor) {
          protective_stop();
          qd_cmd = qd_;
          break;
        }
      }
      break;
    }
    case Motion::kSpeed:
      qd_cmd = target_qd_;
      for (std::size_t i = 0; i < 6; ++i) {
        if (std::abs(qd_cmd[i]) > limits_.qd_max_rad_s[i] * kOverSpeedFactor) {
          protective_stop();
          qd_cmd = qd_;
          break;
        }
      }
      break;
    case Motion::kStop:
      break;  // qd_cmd = 0, reached under the deceleration limit below
  }
  const bool stopping = motion_ == Motion::kStop || motion_ == Motion::kHold || !can_move();
  for (std::size_t i = 0; i < 6; ++i) {
    const double a = stopping && motion_ == Motion::kStop
                         ? accel_
                         : (motion_ == Motion::kSpeed ? accel_ : limits_.qdd_max_rad_s2[i]);
    const double amax = std::min(a, limits_.qdd_max_rad_s2[i]) * dt;
    double v = stopping ? 0.0 : qd_cmd[i];
    v = std::clamp(v, qd_[i] - amax, qd_[i] + amax);
    // The speed limit last: it wins over the ramp. A plant whose joint a collision kicked past the
    // limit (the measured qd_) would otherwise be commanded to keep going nearly that fast.
    v = std::clamp(v, -limits_.qd_max_rad_s[i], limits_.qd_max_rad_s[i]);
    if (mode_ != RobotMode::kRunning) {
      v = 0.0;  // brakes engaged
    }
    qd_cmd[i] = v;
  }
  plant_->step(qd_cmd, dt, q_, qd_);
  for (std::size_t i = 0; i < 6; ++i) {
    q_[i] = std::clamp(q_[i], limits_.q_min_rad[i], limits_.q_max_rad[i]);
  }
  if (motion_ == Motion::kServo && can_move()) {
    target_q_ = servo_target_;
    target_qd_ = qd_;
  } else {
    target_q_ = q_;
    target_qd_ = qd_;
  }
}

}  // namespace labmm::drivers::sim
