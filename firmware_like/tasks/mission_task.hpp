#pragma once
// The mission task (10 Hz, core 1): reads every input topic at its release (LET), steps the
// mission state machine (mission/mission_logic.hpp), and publishes its commands (arm, planning,
// gripper, base goal, base safety: the operator's e-stop and re-enable) and its status. The
// base's state and the arm driver's events are inputs, so a base or arm fault holds the mission.
// Allocation-free; events are kept in the logic's fixed array.
#include "labmm/core/runtime/cyclic_task.hpp"
#include "labmm/core/runtime/latest.hpp"
#include "labmm/core/runtime/latest_reader.hpp"
#include "labmm/core/runtime/latest_writer.hpp"
#include "labmm/core/runtime/messages/arm_msgs.hpp"
#include "labmm/core/runtime/messages/base_msgs.hpp"
#include "labmm/core/runtime/messages/grasp_msgs.hpp"
#include "labmm/core/runtime/messages/gripper_msgs.hpp"
#include "labmm/core/runtime/messages/mission_msgs.hpp"
#include "mission/mission_logic.hpp"

namespace labmm::firmware {

// The topics the mission task reads and writes (owned by the wiring).
struct MissionTaskTopics {
  const core::runtime::Latest<core::runtime::ArmStateMsg>& arm_state;
  const core::runtime::Latest<core::runtime::ArmProgressMsg>& arm_progress;
  const core::runtime::Latest<core::runtime::ObjectInBaseMsg>& object_in_base;
  const core::runtime::Latest<core::runtime::GraspResultMsg>& grasp_result;
  const core::runtime::Latest<core::runtime::GraspChoiceMsg>& grasp_choice;
  const core::runtime::Latest<core::runtime::PlanResultMsg>& plan_result;
  const core::runtime::Latest<core::runtime::GripperStatusMsg>& gripper_status;
  const core::runtime::Latest<core::runtime::BaseNavStatusMsg>& base_nav;
  const core::runtime::Latest<core::runtime::OperatorMsg>& operator_input;
  const core::runtime::Latest<core::runtime::BaseStateMsg>& base_state;
  const core::runtime::Latest<core::runtime::ArmEventsMsg>& arm_events;
  core::runtime::Latest<core::runtime::ArmCommandMsg>& arm_command;
  core::runtime::Latest<core::runtime::PlanningRequestMsg>& planning_request;
  core::runtime::Latest<core::runtime::GripperCommandMsg>& gripper_command;
  core::runtime::Latest<core::runtime::BaseGoalMsg>& base_goal;
  core::runtime::Latest<core::runtime::BaseSafetyMsg>& base_safety;
  core::runtime::Latest<core::runtime::MissionStatusMsg>& mission_status;
};

class MissionTask final : public core::runtime::CyclicTask {
 public:
  MissionTask(mission::MissionLogic& logic, const MissionTaskTopics& topics);

  void step(const core::runtime::Tick& tick) override;

 private:
  mission::MissionLogic& logic_;
  core::runtime::LatestReader<core::runtime::ArmStateMsg> arm_state_;
  core::runtime::LatestReader<core::runtime::ArmProgressMsg> arm_progress_;
  core::runtime::LatestReader<core::runtime::ObjectInBaseMsg> object_in_base_;
  core::runtime::LatestReader<core::runtime::GraspResultMsg> grasp_result_;
  core::runtime::LatestReader<core::runtime::GraspChoiceMsg> grasp_choice_;
  core::runtime::LatestReader<core::runtime::PlanResultMsg> plan_result_;
  core::runtime::LatestReader<core::runtime::GripperStatusMsg> gripper_status_;
  core::runtime::LatestReader<core::runtime::BaseNavStatusMsg> base_nav_;
  core::runtime::LatestReader<core::runtime::OperatorMsg> operator_;
  core::runtime::LatestReader<core::runtime::BaseStateMsg> base_state_;
  core::runtime::LatestReader<core::runtime::ArmEventsMsg> arm_events_;
  core::runtime::LatestWriter<core::runtime::ArmCommandMsg> arm_command_;
  core::runtime::LatestWriter<core::runtime::PlanningRequestMsg> planning_request_;
  core::runtime::LatestWriter<core::runtime::GripperCommandMsg> gripper_command_;
  core::runtime::LatestWriter<core::runtime::BaseGoalMsg> base_goal_;
  core::runtime::LatestWriter<core::runtime::BaseSafetyMsg> base_safety_;
  core::runtime::LatestWriter<core::runtime::MissionStatusMsg> mission_status_;
  mission::MissionInputs in_{};
  mission::MissionOutputs out_{};
};

}  // namespace labmm::firmware
