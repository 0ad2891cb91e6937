#pragma once
// A joint-space model of a UR arm as its controller sees it: power and brake states, servoj
// tracking (lookahead and gain), speedj, stopj, joint speed / acceleration limits and the safety
// system's protective stop on an over-speed motion. The motion itself goes through an ArmPlant,
// the hook by which the Bullet simulation can drive its arm instead of the ideal integrator.
#include <array>
#include <cstdint>
#include <string_view>

#include "labmm/core/runtime/messages/arm_msgs.hpp"

namespace labmm::drivers::sim {

using Joints = std::array<double, 6>;

// The physical arm: takes the joint velocity the controller commands for one cycle and reports
// where the joints are. The default integrates ideally; the Bullet world plugs in its own.
class ArmPlant {
 public:
  virtual ~ArmPlant() = default;
  virtual void step(const Joints& qd_cmd_rad_s, double dt_s, Joints& q_rad, Joints& qd_rad_s) = 0;
  // True while the tool touches something (the simulated world's contacts); the ideal plant
  // touches nothing. The program's tool-contact detection reads it.
  virtual bool tool_in_contact() const { return false; }
};

class IdealPlant final : public ArmPlant {
 public:
  void step(const Joints& qd_cmd, double dt_s, Joints& q, Joints& qd) override {
    for (std::size_t i = 0; i < 6; ++i) {
      q[i] += qd_cmd[i] * dt_s;
      qd[i] = qd_cmd[i];
    }
  }
};

enum class ArmModel : std::uint8_t { kUr5e, kUr5 };

struct ArmLimits {
  Joints q_min_rad{};
  Joints q_max_rad{};
  Joints qd_max_rad_s{};
  Joints qdd_max_rad_s2{};
};

ArmLimits limits_of(ArmModel model);

class JointModel {
 public:
  using RobotMode = core::runtime::ArmRobotMode;
  using SafetyMode = core::runtime::ArmSafetyMode;

  explicit JointModel(ArmModel model, ArmPlant* plant = nullptr);

  // --- commands (what URScript and the dashboard do) ---
  void power_on();       // POWER_OFF -> (booting delay) -> IDLE
  void power_off();      // -> POWER_OFF, motion stops
  void brake_release();  // IDLE -> RUNNING after the brake-release delay
  bool unlock_protective_stop();
  void emergency_stop();
  void release_emergency_stop();
  // servoj(q, t, lookahead_time, gain): target for this cycle.
  void servoj(const Joints& q_target_rad, double lookahead_time_s, double gain);
  void speedj(const Joints& qd_target_rad_s, double a_rad_s2);
  void stopj(double a_rad_s2);

  // Advances one controller cycle.
  void step(double dt_s);

  const Joints& q() const { return q_; }
  const Joints& qd() const { return qd_; }
  const Joints& target_q() const { return target_q_; }
  const Joints& target_qd() const { return target_qd_; }
  void set_q(const Joints& q) { q_ = target_q_ = q; }
  RobotMode robot_mode() const { return mode_; }
  SafetyMode safety_mode() const { return safety_; }
  bool powered() const {
    return mode_ == RobotMode::kIdle || mode_ == RobotMode::kRunning ||
           mode_ == RobotMode::kPowerOn;
  }
  bool can_move() const { return mode_ == RobotMode::kRunning && safety_ == SafetyMode::kNormal; }
  const ArmLimits& limits() const { return limits_; }
  std::uint64_t protective_stops() const { return protective_stops_; }
  bool tool_in_contact() const { return plant_->tool_in_contact(); }
  // Enters PROTECTIVE_STOP (over-speed, or URScript's protective_stop()).
  void protective_stop();

 private:
  enum class Motion : std::uint8_t { kHold, kServo, kSpeed, kStop };

  ArmLimits limits_;
  IdealPlant ideal_;
  ArmPlant* plant_;
  Joints q_{};
  Joints qd_{};
  Joints target_q_{};
  Joints target_qd_{};
  Joints servo_target_{};
  double lookahead_s_ = 0.03;
  double gain_ = 2000.0;
  double accel_ = 4.0;
  Motion motion_ = Motion::kHold;
  RobotMode mode_ = RobotMode::kPowerOff;
  SafetyMode safety_ = SafetyMode::kNormal;
  double transition_s_ = 0.0;  // remaining time of a power-on / brake-release transition
  RobotMode transition_to_ = RobotMode::kPowerOff;
  std::uint64_t protective_stops_ = 0;
};

}  // namespace labmm::drivers::sim
