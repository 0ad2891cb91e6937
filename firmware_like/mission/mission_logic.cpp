#include "mission/mission_logic.hpp"

#include <algorithm>
#include <cmath>

#include "labmm/core/robot/forward_kinematics.hpp"
#include "mission/camera_view.hpp"
#include "mission/pose_codec.hpp"

namespace labmm::firmware::mission {

namespace rt = core::runtime;
namespace robot = core::robot;
using rt::MissionReason;
using rt::MissionState;

const char* to_string(MissionState s) {
  switch (s) {
    case MissionState::kNavigate:
      return "navigate";
    case MissionState::kSearch:
      return "search";
    case MissionState::kDetect:
      return "detect";
    case MissionState::kTrack:
      return "track";
    case MissionState::kChooseGrasp:
      return "choose_grasp";
    case MissionState::kPlan:
      return "plan";
    case MissionState::kApproach:
      return "approach";
    case MissionState::kClose:
      return "close";
    case MissionState::kLift:
      return "lift";
    case MissionState::kVerify:
      return "verify";
    case MissionState::kRetreat:
      return "retreat";
    case MissionState::kLost:
      return "lost";
    case MissionState::kSucceeded:
      return "succeeded";
    case MissionState::kLostObject:
      return "lost_object";
    case MissionState::kUnreachable:
      return "unreachable";
    case MissionState::kPlanningFailed:
      return "planning_failed";
    case MissionState::kProtectiveStop:
      return "protective_stop";
    case MissionState::kAborted:
      return "aborted";
    case MissionState::kTimeout:
      return "timeout";
    case MissionState::kArmFault:
      return "arm_fault";
    case MissionState::kBaseFault:
      return "base_fault";
  }
  return "?";
}

const char* to_string(MissionReason r) {
  switch (r) {
    case MissionReason::kStart:
      return "start";
    case MissionReason::kArrived:
      return "arrived";
    case MissionReason::kAtObservation:
      return "at_observation";
    case MissionReason::kObjectSeen:
      return "object_seen";
    case MissionReason::kDetectionConfirmed:
      return "detection_confirmed";
    case MissionReason::kDetectionDropped:
      return "detection_dropped";
    case MissionReason::kObjectStill:
      return "object_still";
    case MissionReason::kObjectMoved:
      return "object_moved";
    case MissionReason::kGraspChosen:
      return "grasp_chosen";
    case MissionReason::kNoFeasibleGrasp:
      return "no_feasible_grasp";
    case MissionReason::kPlanSolved:
      return "plan_solved";
    case MissionReason::kPlanFailed:
      return "plan_failed";
    case MissionReason::kAtPreGrasp:
      return "at_pre_grasp";
    case MissionReason::kAtGrasp:
      return "at_grasp";
    case MissionReason::kGripperHolding:
      return "gripper_holding";
    case MissionReason::kGripperEmpty:
      return "gripper_empty";
    case MissionReason::kLifted:
      return "lifted";
    case MissionReason::kHeld:
      return "held";
    case MissionReason::kDropped:
      return "dropped";
    case MissionReason::kObjectLost:
      return "object_lost";
    case MissionReason::kReacquired:
      return "reacquired";
    case MissionReason::kLostTimeout:
      return "lost_timeout";
    case MissionReason::kProtectiveStop:
      return "protective_stop";
    case MissionReason::kOperatorAbort:
      return "operator_abort";
    case MissionReason::kTimeout:
      return "timeout";
    case MissionReason::kRetreated:
      return "retreated";
    case MissionReason::kArmFault:
      return "arm_fault";
    case MissionReason::kArmDisconnected:
      return "arm_disconnected";
    case MissionReason::kArmProgramStopped:
      return "arm_program_stopped";
    case MissionReason::kBaseEstop:
      return "base_estop";
    case MissionReason::kBaseBusOff:
      return "base_bus_off";
    case MissionReason::kBaseStaleFeedback:
      return "base_stale_feedback";
    case MissionReason::kBaseLinkDown:
      return "base_link_down";
    case MissionReason::kBaseDriveFault:
      return "base_drive_fault";
  }
  return "?";
}

const char* outcome_of(MissionState s) {
  // A terminal state's name is its outcome, except that success is called so.
  if (s == MissionState::kSucceeded) return "success";
  return core::runtime::is_terminal(s) ? to_string(s) : "running";
}

MissionLogic::MissionLogic(const robot::ArmModel& model, const robot::ArmFrames& frames,
                           const MissionOptions& options, const robot::Joints& observe_q)
    : model_(model), frames_(frames), options_(options), observe_q_(observe_q) {}

void MissionLogic::enter(MissionState s, MissionReason r, std::int64_t now_ns) {
  if (event_count_ < events_.size()) {
    events_[event_count_++] = {now_ns, s, state_, r};
  } else {
    ++dropped_events_;
  }
  state_ = s;
  reason_ = r;
  state_since_ns_ = now_ns;
}

void MissionLogic::command_joints(const robot::Joints& q) {
  const std::uint32_t seq = arm_.seq + 1;
  arm_ = {};
  arm_.seq = seq;
  arm_.mode = rt::ArmCommandMode::kJointPath;
  arm_.waypoint_count = 1;
  arm_.waypoints[0] = to_array(q);
  arm_.max_joint_speed_rad_s = options_.joint_speed_rad_s;
}

void MissionLogic::command_path(const rt::PlanResultMsg& plan) {
  const std::uint32_t seq = arm_.seq + 1;
  arm_ = {};
  arm_.seq = seq;
  arm_.mode = rt::ArmCommandMode::kJointPath;
  arm_.waypoint_count = plan.waypoint_count;
  arm_.waypoints = plan.waypoints;
  arm_.max_joint_speed_rad_s = options_.joint_speed_rad_s;
}

void MissionLogic::command_flange(const robot::Pose& T, double speed_mps) {
  const std::uint32_t seq = arm_.seq + 1;
  arm_ = {};
  arm_.seq = seq;
  arm_.mode = rt::ArmCommandMode::kCartesian;
  arm_.T_base_flange = to_row_major(T);
  arm_.max_speed_mps = speed_mps;
  arm_.max_rot_rad_s = 0.6;
}

void MissionLogic::command_hold() {
  if (arm_.mode == rt::ArmCommandMode::kHold) return;
  const std::uint32_t seq = arm_.seq + 1;
  arm_ = {};
  arm_.seq = seq;
  arm_.mode = rt::ArmCommandMode::kHold;
}

// The flange pose that puts the camera stand_off_m from the object, looking at it from the base
// side (camera_view.hpp), its x axis along the object's x (the image stays upright as it turns).
void MissionLogic::follow(const rt::ObjectInBaseMsg& object) {
  const robot::Pose base_T_obj = from_row_major(object.T_base_object);
  const robot::Pose cam = look_at_camera(base_T_obj.translation(), options_.stand_off_m,
                                         options_.view_elevation_rad, base_T_obj.linear().col(0));
  const robot::Pose target = cam * frames_.T_flange_camera.inverse();
  if (arm_.mode == rt::ArmCommandMode::kCartesian && state_ == MissionState::kTrack) {
    arm_.T_base_flange = to_row_major(target);  // the same motion, a moved goal
  } else {
    command_flange(target, options_.follow_speed_mps);
  }
}

// The follow goal moves with every frame's pose noise (a tenth of a millimetre, a few at the
// flange through the view's lever), so the arm task's "reached" (0.2 mm, 2 mrad, joints caught
// up) may not hold for seconds after the book stopped. Settled over the object is the flange
// near the latest goal, which a still book makes a still goal.
bool MissionLogic::settled_over_object(const MissionInputs& in) const {
  if (in.progress.seq != arm_.seq) return false;
  if (in.progress.reached) return true;
  const robot::Pose actual = from_row_major(in.progress.T_base_flange);
  const robot::Pose goal = from_row_major(arm_.T_base_flange);
  const double angle = Eigen::AngleAxisd(actual.linear().transpose() * goal.linear()).angle();
  return (goal.translation() - actual.translation()).norm() <= options_.follow_settled_m &&
         std::abs(angle) <= options_.follow_settled_rad;
}

void MissionLogic::request(rt::PlanningKind kind, const MissionInputs& in) {
  const std::uint32_t seq = planning_.seq + 1;
  planning_ = {};
  planning_.seq = seq;
  planning_.stamp_ns = in.now_ns;
  planning_.kind = kind;
  // The edge grasp takes the object's -y edge: if its +y edge is the one facing the arm, the
  // same grasp applies to the object turned by π about its normal (a rectangle's symmetry).
  robot::Pose T = from_row_major(object_.T_base_object);
  const Eigen::Vector3d to_base(-T.translation().x(), -T.translation().y(), 0.0);
  if (T.linear().col(1).dot(to_base) > 0.0) {
    T.linear() =
        T.linear() *
        Eigen::AngleAxisd(3.14159265358979323846, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  }
  planning_.T_base_object = to_row_major(T);
  planning_.q_start_rad = in.arm.q_rad;
}

void MissionLogic::gripper(rt::GripperCommandKind kind, double opening_m, std::int64_t now_ns) {
  gripper_ = {};
  gripper_.stamp_ns = now_ns;
  gripper_.kind = kind;
  gripper_.opening_m = opening_m;
  gripper_.speed_mps = options_.gripper_speed_mps;
  gripper_.force_n = options_.gripper_force_n;
  gripper_new_ = true;
}

rt::MissionReason MissionLogic::arm_fault(const MissionInputs& in) const {
  const rt::ArmEventsMsg& e = in.arm_events;
  const rt::ArmEventsMsg& e0 = arm_events_at_start_;
  if (e.protective_stops > e0.protective_stops || e.emergency_stops > e0.emergency_stops) {
    return MissionReason::kProtectiveStop;  // even one too short for the 10 Hz state to show
  }
  if (e.program_stops > e0.program_stops) return MissionReason::kArmProgramStopped;
  if (e.disconnects > e0.disconnects) return MissionReason::kArmDisconnected;
  return MissionReason::kStart;
}

rt::MissionReason MissionLogic::base_fault(const MissionInputs& in) {
  if (!in.have_base) return MissionReason::kStart;
  const rt::BaseStateMsg& b = in.base;
  if (!base_running_seen_) {
    // Start-up (configuring the drives) is not a fault; from the first running state on, a
    // stop is, and so is any fault counted since (a bus-off shorter than a mission release).
    if (b.mode != rt::BaseMode::kRunning) return MissionReason::kStart;
    base_running_seen_ = true;
    base_when_running_ = b;
  }
  const rt::BaseStateMsg& b0 = base_when_running_;
  if (b.mode == rt::BaseMode::kEstop || (b.faults & rt::kBaseFaultEstop) != 0) {
    return MissionReason::kBaseEstop;
  }
  if (b.mode == rt::BaseMode::kBusOff || b.bus_offs > b0.bus_offs)
    return MissionReason::kBaseBusOff;
  if (b.mode == rt::BaseMode::kLinkDown || b.link_downs > b0.link_downs) {
    return MissionReason::kBaseLinkDown;
  }
  if (b.mode == rt::BaseMode::kStaleFeedback || b.stale_faults > b0.stale_faults) {
    return MissionReason::kBaseStaleFeedback;
  }
  if (b.mode == rt::BaseMode::kFault || (b.faults & rt::kBaseFaultDrive) != 0) {
    return MissionReason::kBaseDriveFault;
  }
  return MissionReason::kStart;
}

void MissionLogic::step(const MissionInputs& in, MissionOutputs& out) {
  const std::int64_t now = in.now_ns;
  const double dt_s = started_ ? static_cast<double>(now - last_ns_) * 1e-9 : 0.0;
  last_ns_ = now;
  gripper_new_ = false;
  if (!started_) {
    started_ = true;
    start_ns_ = now;
    arm_events_at_start_ = in.arm_events;
    state_since_ns_ = now;
    last_seen_ns_ = now;
    enter(options_.drive_base ? MissionState::kNavigate : MissionState::kSearch,
          MissionReason::kStart, now);
    gripper(rt::GripperCommandKind::kActivate, 0.0, now);
    base_ = {now, options_.drive_base, options_.workstation_x_m, options_.workstation_y_m,
             options_.workstation_yaw_rad};
    if (!options_.drive_base) command_joints(observe_q_);
  }
  if (in.object_new && in.object.detected) {
    object_ = in.object;
    last_seen_ns_ = now;
  }

  // Conditions that end the mission from any running state, most severe first.
  const MissionReason arm_reason = arm_fault(in);
  const MissionReason base_reason = base_fault(in);
  if (!finished()) {
    if (in.op.abort) {
      enter(MissionState::kAborted, MissionReason::kOperatorAbort, now);
    } else if ((in.have_arm && (in.arm.safety_mode == rt::ArmSafetyMode::kProtectiveStop ||
                                in.arm.safety_mode == rt::ArmSafetyMode::kSystemEmergencyStop ||
                                in.arm.safety_mode == rt::ArmSafetyMode::kRobotEmergencyStop)) ||
               arm_reason == MissionReason::kProtectiveStop) {
      enter(MissionState::kProtectiveStop, MissionReason::kProtectiveStop, now);
    } else if (arm_reason != MissionReason::kStart) {
      enter(MissionState::kArmFault, arm_reason, now);
    } else if (base_reason != MissionReason::kStart) {
      enter(MissionState::kBaseFault, base_reason, now);
    } else if (static_cast<double>(now - start_ns_) * 1e-9 > options_.timeout_s) {
      enter(MissionState::kTimeout, MissionReason::kTimeout, now);
    }
    if (finished()) {
      command_hold();
      base_.active = false;
    }
  }

  switch (state_) {
    case MissionState::kNavigate:
      if (in.nav.arrived) {
        enter(MissionState::kSearch, MissionReason::kArrived, now);
        command_joints(observe_q_);
      }
      break;
    case MissionState::kSearch:
      if (in.object_new && in.object.detected) {
        confirmations_ = 1;
        enter(MissionState::kDetect, MissionReason::kObjectSeen, now);
      } else if (since_s(now) > options_.search_timeout_s) {
        enter(MissionState::kLostObject, MissionReason::kLostTimeout, now);  // not found
        command_hold();
      }
      break;
    case MissionState::kDetect:
      if (in.object_new) {
        if (in.object.detected) {
          if (++confirmations_ >= options_.confirm_frames) {
            enter(MissionState::kTrack, MissionReason::kDetectionConfirmed, now);
            still_since_ns_ = -1;
            follow(object_);
          }
        } else {
          enter(MissionState::kSearch, MissionReason::kDetectionDropped, now);
        }
      }
      break;
    case MissionState::kTrack:
    case MissionState::kLost: {
      if (state_ == MissionState::kLost) {
        if (in.object_new && in.object.detected) {
          enter(MissionState::kTrack, MissionReason::kReacquired, now);
          still_since_ns_ = -1;
          command_hold();  // a fresh follow motion from here
          follow(object_);
        } else if (since_s(now) > options_.lost_timeout_s) {
          enter(MissionState::kLostObject, MissionReason::kLostTimeout, now);
          command_hold();
        }
        break;
      }
      if (static_cast<double>(now - last_seen_ns_) * 1e-9 > options_.lost_time_s) {
        enter(MissionState::kLost, MissionReason::kObjectLost, now);
        command_hold();
        break;
      }
      if (in.object_new && in.object.detected) {
        follow(object_);
        if (in.object.speed_mps < options_.still_speed_mps) {
          if (still_since_ns_ < 0) still_since_ns_ = now;
        } else {
          still_since_ns_ = -1;
        }
      }
      // Still long enough, and the arm has settled over it (the pose is from a quiet camera).
      if (still_since_ns_ >= 0 &&
          static_cast<double>(now - still_since_ns_) * 1e-9 >= options_.still_time_s &&
          settled_over_object(in)) {
        enter(MissionState::kChooseGrasp, MissionReason::kObjectStill, now);
        command_hold();
        request(rt::PlanningKind::kSelectGrasp, in);
      }
      break;
    }
    case MissionState::kChooseGrasp:
      if (in.object_new && in.object.detected && in.object.speed_mps > options_.moved_speed_mps) {
        enter(MissionState::kTrack, MissionReason::kObjectMoved, now);
        still_since_ns_ = -1;
        follow(object_);
        break;
      }
      if (in.grasp.seq == planning_.seq && in.grasp.status == rt::PlanningStatus::kDone &&
          in.choice.object_stamp_ns == planning_.stamp_ns) {
        choice_ = in.choice;
        grasp_flange_ = from_row_major(choice_.T_base_tcp) * frames_.T_flange_tcp.inverse();
        enter(MissionState::kPlan, MissionReason::kGraspChosen, now);
        request(rt::PlanningKind::kPlanToJoints, in);
        planning_.q_goal_rad = in.grasp.pre_grasp_q_rad;
      } else if (in.grasp.seq == planning_.seq && in.grasp.status == rt::PlanningStatus::kFailed) {
        enter(MissionState::kUnreachable, MissionReason::kNoFeasibleGrasp, now);
      }
      break;
    case MissionState::kPlan:
      if (in.plan.seq == planning_.seq && in.plan.status == rt::PlanningStatus::kDone) {
        enter(MissionState::kApproach, MissionReason::kPlanSolved, now);
        approach_phase_ = 0;
        command_path(in.plan);
        gripper(rt::GripperCommandKind::kMove, std::clamp(choice_.opening_m, 0.0, 0.05), now);
      } else if (in.plan.seq == planning_.seq && in.plan.status == rt::PlanningStatus::kFailed) {
        enter(MissionState::kPlanningFailed, MissionReason::kPlanFailed, now);
      }
      break;
    case MissionState::kApproach:
      if (in.progress.seq == arm_.seq && in.progress.ik_failed) {
        enter(MissionState::kUnreachable, MissionReason::kArmFault, now);
        command_hold();
      } else if (arm_done(in)) {
        if (approach_phase_ == 0) {
          approach_phase_ = 1;
          command_flange(grasp_flange_, options_.approach_speed_mps);
        } else {
          enter(MissionState::kClose, MissionReason::kAtGrasp, now);
          gripper_seq_at_close_ = in.gripper.command_seq;
          gripper(rt::GripperCommandKind::kMove, 0.0, now);
        }
      }
      break;
    case MissionState::kClose:
      // The close command is accepted (command_seq advances), then completes.
      if (in.gripper.command_seq > gripper_seq_at_close_ &&
          in.gripper.command_result == rt::GripperCommandResult::kDone) {
        if (in.gripper.holding) {
          enter(MissionState::kLift, MissionReason::kGripperHolding, now);
          robot::Pose up = grasp_flange_;
          up.translation().z() += options_.lift_m;
          lift_start_z_m_ = from_row_major(in.progress.T_base_flange).translation().z();
          command_flange(up, options_.lift_speed_mps);
        } else {
          enter(MissionState::kLostObject, MissionReason::kGripperEmpty, now);
        }
      } else if (in.gripper.command_seq > gripper_seq_at_close_ &&
                 in.gripper.command_result == rt::GripperCommandResult::kFailed) {
        enter(MissionState::kLostObject, MissionReason::kGripperEmpty, now);
      }
      break;
    case MissionState::kLift:
    case MissionState::kVerify:
    case MissionState::kRetreat:
      lift_m_ = from_row_major(in.progress.T_base_flange).translation().z() - lift_start_z_m_;
      if (!in.gripper.holding) {
        enter(MissionState::kLostObject, MissionReason::kDropped, now);
        command_hold();
        break;
      }
      if (state_ == MissionState::kLift) {
        if (in.progress.seq == arm_.seq && in.progress.ik_failed) {
          enter(MissionState::kUnreachable, MissionReason::kArmFault, now);
          command_hold();
        } else if (arm_done(in)) {
          enter(MissionState::kVerify, MissionReason::kLifted, now);
          held_s_ = 0.0;
        }
      } else if (state_ == MissionState::kVerify) {
        held_s_ += dt_s;
        if (held_s_ >= options_.hold_s) {
          enter(MissionState::kRetreat, MissionReason::kHeld, now);
          robot::Pose back = grasp_flange_;
          back.translation().z() += options_.lift_m + options_.pre_grasp_m;
          command_flange(back, options_.retreat_speed_mps);
        }
      } else if (arm_done(in)) {
        enter(MissionState::kSucceeded, MissionReason::kRetreated, now);
      }
      break;
    default:  // terminal: hold everything
      break;
  }

  out.arm = arm_;
  out.arm.stamp_ns = now;
  out.planning = planning_;
  out.gripper = gripper_;
  out.gripper_new = gripper_new_;
  out.base = base_;
  out.base.stamp_ns = now;
  out.base_safety.stamp_ns = now;
  out.base_safety.estop_pressed = in.op.estop_pressed;
  out.base_safety.enable_requests = in.op.enable_requests;
  out.status.stamp_ns = now;
  out.status.state = state_;
  out.status.reason = reason_;
  out.status.events = static_cast<std::uint32_t>(event_count_ + dropped_events_);
  out.status.state_since_ns = state_since_ns_;
  out.status.object_speed_mps = object_.speed_mps;
  out.status.lift_m = lift_m_;
  out.status.held_s = held_s_;
}

}  // namespace labmm::firmware::mission
