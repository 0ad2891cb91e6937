#include "tasks/mission_task.hpp"

namespace labmm::firmware {

namespace rt = core::runtime;

MissionTask::MissionTask(mission::MissionLogic& logic, const MissionTaskTopics& t)
    : logic_(logic),
      arm_state_(t.arm_state),
      arm_progress_(t.arm_progress),
      object_in_base_(t.object_in_base),
      grasp_result_(t.grasp_result),
      grasp_choice_(t.grasp_choice),
      plan_result_(t.plan_result),
      gripper_status_(t.gripper_status),
      base_nav_(t.base_nav),
      operator_(t.operator_input),
      base_state_(t.base_state),
      arm_events_(t.arm_events),
      arm_command_(t.arm_command, "mission"),
      planning_request_(t.planning_request, "mission"),
      gripper_command_(t.gripper_command, "mission"),
      base_goal_(t.base_goal, "mission"),
      base_safety_(t.base_safety, "mission"),
      mission_status_(t.mission_status, "mission") {}

void MissionTask::step(const rt::Tick& tick) {
  in_.now_ns = tick.release_ns;
  in_.have_arm = arm_state_.read(tick, in_.arm);
  arm_progress_.read(tick, in_.progress);
  // Frames processed since the last release: the newest one counts (the 10 Hz mission sees
  // every third 30 Hz frame; the perception task's filter has seen them all).
  in_.object_new = object_in_base_.update(tick, in_.object);
  grasp_result_.read(tick, in_.grasp);
  grasp_choice_.read(tick, in_.choice);
  plan_result_.read(tick, in_.plan);
  gripper_status_.read(tick, in_.gripper);
  base_nav_.read(tick, in_.nav);
  operator_.read(tick, in_.op);
  in_.have_base = base_state_.read(tick, in_.base);
  arm_events_.read(tick, in_.arm_events);

  logic_.step(in_, out_);

  arm_command_.publish(tick, out_.arm);
  planning_request_.publish(tick, out_.planning);
  if (out_.gripper_new) gripper_command_.publish(tick, out_.gripper);
  base_goal_.publish(tick, out_.base);
  base_safety_.publish(tick, out_.base_safety);
  mission_status_.publish(tick, out_.status);
}

}  // namespace labmm::firmware
