#pragma once
// The mission's state machine, as a pure function of its inputs (the mission task reads them
// from the topics at each 10 Hz release and publishes the outputs): no I/O, no clock, so the
// unit tests drive it with fake inputs through every path (lost object, unreachable grasp,
// planning failure, protective stop, operator abort, timeout, arm and base faults).
//
//   navigate → search → detect → track (follow at a stand-off) → choose grasp (once still)
//   → plan (to the pre-grasp joints) → approach (plan, then straight in) → close → lift
//   → verify (held for hold_s) → retreat → succeeded
// with lost (re-search, bounded) while tracking, and the terminal failures. Every state change
// is an event (time, new state, old state, reason), kept in a fixed array.
#include <array>
#include <cstdint>
#include <span>

#include "labmm/core/robot/dh_model.hpp"
#include "labmm/core/robot/frames.hpp"
#include "labmm/core/runtime/messages/arm_msgs.hpp"
#include "labmm/core/runtime/messages/base_msgs.hpp"
#include "labmm/core/runtime/messages/grasp_msgs.hpp"
#include "labmm/core/runtime/messages/gripper_msgs.hpp"
#include "labmm/core/runtime/messages/mission_msgs.hpp"
#include "mission/mission_options.hpp"

namespace labmm::firmware::mission {

struct MissionInputs {
  std::int64_t now_ns = 0;
  bool have_arm = false;
  core::runtime::ArmStateMsg arm{};
  core::runtime::ArmProgressMsg progress{};
  bool object_new = false;  // a frame was processed since the last release
  core::runtime::ObjectInBaseMsg object{};
  core::runtime::GraspResultMsg grasp{};
  core::runtime::GraspChoiceMsg choice{};
  core::runtime::PlanResultMsg plan{};
  core::runtime::GripperStatusMsg gripper{};
  core::runtime::BaseNavStatusMsg nav{};
  core::runtime::OperatorMsg op{};
  bool have_base = false;
  core::runtime::BaseStateMsg base{};
  core::runtime::ArmEventsMsg arm_events{};
};

struct MissionOutputs {
  core::runtime::ArmCommandMsg arm{};
  core::runtime::PlanningRequestMsg planning{};
  core::runtime::GripperCommandMsg gripper{};
  bool gripper_new = false;  // publish the gripper command only then: each one is applied once
  core::runtime::BaseGoalMsg base{};
  core::runtime::BaseSafetyMsg base_safety{};  // the operator's e-stop and re-enable, forwarded
  core::runtime::MissionStatusMsg status{};
};

const char* to_string(core::runtime::MissionState s);
const char* to_string(core::runtime::MissionReason r);
// The outcome of a terminal state as `labmm sim` prints it ("success", "lost_object", ...);
// "running" for the others.
const char* outcome_of(core::runtime::MissionState s);

class MissionLogic {
 public:
  static constexpr std::size_t kMaxEvents = 128;

  // observe_q: the observation posture (MissionSystem solves it from the options).
  MissionLogic(const core::robot::ArmModel& model, const core::robot::ArmFrames& frames,
               const MissionOptions& options, const core::robot::Joints& observe_q);

  // One release: reads the inputs, updates the state, fills the outputs (every field, every
  // release: the task publishes them as they are).
  void step(const MissionInputs& in, MissionOutputs& out);

  core::runtime::MissionState state() const { return state_; }
  bool finished() const { return core::runtime::is_terminal(state_); }
  std::span<const core::runtime::MissionEventMsg> events() const {
    return {events_.data(), event_count_};
  }
  std::uint64_t dropped_events() const { return dropped_events_; }

 private:
  void enter(core::runtime::MissionState s, core::runtime::MissionReason r, std::int64_t now_ns);
  void command_joints(const core::robot::Joints& q);
  void command_path(const core::runtime::PlanResultMsg& plan);
  void command_flange(const core::robot::Pose& T, double speed_mps);
  void command_hold();
  void follow(const core::runtime::ObjectInBaseMsg& object);
  void request(core::runtime::PlanningKind kind, const MissionInputs& in);
  void gripper(core::runtime::GripperCommandKind kind, double opening_m, std::int64_t now_ns);
  bool settled_over_object(const MissionInputs& in) const;
  // A fault of the arm's driver or of the base since the mission started: the reason, or kStart
  // for none. Faults hold the mission (a terminal state) rather than drive on through them.
  core::runtime::MissionReason arm_fault(const MissionInputs& in) const;
  core::runtime::MissionReason base_fault(const MissionInputs& in);
  bool arm_done(const MissionInputs& in) const {
    return in.progress.seq == arm_.seq && in.progress.reached;
  }
  double since_s(std::int64_t now_ns) const {
    return static_cast<double>(now_ns - state_since_ns_) * 1e-9;
  }

  const core::robot::ArmModel& model_;
  core::robot::ArmFrames frames_;
  MissionOptions options_;
  core::robot::Joints observe_q_;

  core::runtime::MissionState state_ = core::runtime::MissionState::kNavigate;
  core::runtime::MissionReason reason_ = core::runtime::MissionReason::kStart;
  bool started_ = false;
  std::int64_t start_ns_ = 0;
  std::int64_t state_since_ns_ = 0;
  std::int64_t last_seen_ns_ = 0;
  std::int64_t still_since_ns_ = -1;
  int confirmations_ = 0;
  int approach_phase_ = 0;  // 0: along the plan, 1: straight in to the grasp
  std::uint32_t gripper_seq_at_close_ = 0;
  double lift_start_z_m_ = 0.0;
  double lift_m_ = 0.0;
  double held_s_ = 0.0;
  std::int64_t last_ns_ = 0;
  core::runtime::ObjectInBaseMsg object_{};  // the last detection
  core::runtime::GraspChoiceMsg choice_{};
  core::robot::Pose grasp_flange_ = core::robot::Pose::Identity();

  core::runtime::ArmCommandMsg arm_{};
  core::runtime::PlanningRequestMsg planning_{};
  core::runtime::GripperCommandMsg gripper_{};
  bool gripper_new_ = false;
  core::runtime::BaseGoalMsg base_{};
  core::runtime::ArmEventsMsg arm_events_at_start_{};
  bool base_running_seen_ = false;
  core::runtime::BaseStateMsg base_when_running_{};  // its fault counters when first running

  std::array<core::runtime::MissionEventMsg, kMaxEvents> events_{};
  std::size_t event_count_ = 0;
  std::uint64_t dropped_events_ = 0;
};

}  // namespace labmm::firmware::mission
