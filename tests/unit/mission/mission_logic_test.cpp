// The mission state machine with fake inputs: every path the brief names (success, lost object,
// unreachable grasp, planning failure, protective stop, operator abort, timeout, empty gripper,
// dropped object, re-acquisition), each state change an event with its reason.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "labmm/core/robot/dh_model.hpp"
#include "labmm/core/robot/frames.hpp"
#include "mission/mission_logic.hpp"
#include "mission/pose_codec.hpp"

namespace rt = labmm::core::runtime;
namespace ms = labmm::firmware::mission;
using rt::MissionState;

namespace {

constexpr std::int64_t kPeriodNs = 100'000'000;

struct Harness {
  Harness() : logic(model, frames, options, observe) {
    in.have_arm = true;
    in.arm.safety_mode = rt::ArmSafetyMode::kNormal;
    in.nav.arrived = false;
    object.detected = true;
    object.T_base_object =
        ms::to_row_major(labmm::core::robot::Pose(Eigen::Translation3d(0.65, -0.1, 0.33)) *
                         Eigen::AngleAxisd(-1.5708, Eigen::Vector3d::UnitZ()));
  }
  // One 10 Hz release. The fake arm reaches every command at once when `arm_reaches`.
  void step(bool see = false, double speed = 0.0) {
    in.now_ns += kPeriodNs;
    in.object_new = see;
    in.object = object;
    in.object.speed_mps = speed;
    if (arm_reaches) {
      in.progress.seq = out.arm.seq;
      in.progress.reached = true;
    }
    logic.step(in, out);
  }
  void run(int n, bool see = false, double speed = 0.0) {
    for (int i = 0; i < n; ++i) step(see, speed);
  }
  std::vector<std::string> reasons() const {
    std::vector<std::string> r;
    for (const auto& e : logic.events()) r.push_back(ms::to_string(e.reason));
    return r;
  }
  // Navigate → search → detect → track → choose_grasp, with the grasp request issued.
  void to_choose_grasp() {
    step();
    in.nav.arrived = true;
    step();
    ASSERT_EQ(logic.state(), MissionState::kSearch);
    run(3, true);  // seen, then confirmed (3 frames)
    ASSERT_EQ(logic.state(), MissionState::kTrack);
    run(10, true, 0.0);  // still for 0.8 s with the arm settled
    ASSERT_EQ(logic.state(), MissionState::kChooseGrasp);
    ASSERT_EQ(out.planning.kind, rt::PlanningKind::kSelectGrasp);
  }
  void answer_grasp(bool ok) {
    in.grasp.seq = out.planning.seq;
    in.grasp.status = ok ? rt::PlanningStatus::kDone : rt::PlanningStatus::kFailed;
    in.choice.object_stamp_ns = out.planning.stamp_ns;
    in.choice.opening_m = 0.05;
    in.choice.T_base_tcp =
        ms::to_row_major(labmm::core::robot::Pose(Eigen::Translation3d(0.55, -0.1, 0.315)));
    step();
  }
  void answer_plan(bool ok) {
    in.plan.seq = out.planning.seq;
    in.plan.status = ok ? rt::PlanningStatus::kDone : rt::PlanningStatus::kFailed;
    in.plan.waypoint_count = 2;
    step();
  }

  labmm::core::robot::ArmModel model = labmm::core::robot::ur5e_model();
  labmm::core::robot::ArmFrames frames;
  labmm::firmware::MissionOptions options;
  labmm::core::robot::Joints observe = labmm::core::robot::Joints::Zero();
  ms::MissionLogic logic;
  ms::MissionInputs in;
  ms::MissionOutputs out;
  rt::ObjectInBaseMsg object;
  bool arm_reaches = true;
};

}  // namespace

TEST(MissionLogic, NominalSequenceEndsInSuccessWithAnEventPerStateChange) {
  Harness h;
  h.to_choose_grasp();
  h.answer_grasp(true);
  ASSERT_EQ(h.logic.state(), MissionState::kPlan);
  EXPECT_EQ(h.out.planning.kind, rt::PlanningKind::kPlanToJoints);
  h.answer_plan(true);
  ASSERT_EQ(h.logic.state(), MissionState::kApproach);
  EXPECT_EQ(h.out.arm.mode, rt::ArmCommandMode::kJointPath);
  EXPECT_TRUE(h.out.gripper_new);  // open to the grasp's opening
  h.step();                        // the plan is done: straight in
  EXPECT_EQ(h.out.arm.mode, rt::ArmCommandMode::kCartesian);
  h.step();  // at the grasp: close
  ASSERT_EQ(h.logic.state(), MissionState::kClose);
  EXPECT_EQ(h.out.gripper.kind, rt::GripperCommandKind::kMove);
  EXPECT_EQ(h.out.gripper.opening_m, 0.0);
  h.in.gripper.command_seq = 1;
  h.in.gripper.command_result = rt::GripperCommandResult::kDone;
  h.in.gripper.holding = true;
  h.step();
  ASSERT_EQ(h.logic.state(), MissionState::kLift);
  h.step();
  ASSERT_EQ(h.logic.state(), MissionState::kVerify);
  h.run(19);
  EXPECT_EQ(h.logic.state(), MissionState::kVerify);  // 1.9 s held
  h.step();
  ASSERT_EQ(h.logic.state(), MissionState::kRetreat);
  h.step();
  EXPECT_EQ(h.logic.state(), MissionState::kSucceeded);
  EXPECT_TRUE(h.logic.finished());
  EXPECT_STREQ(ms::outcome_of(h.logic.state()), "success");
  const std::vector<std::string> expected = {
      "start",           "arrived",      "object_seen", "detection_confirmed",
      "object_still",    "grasp_chosen", "plan_solved", "at_grasp",
      "gripper_holding", "lifted",       "held",        "retreated"};
  EXPECT_EQ(h.reasons(), expected);
}

TEST(MissionLogic, LosingTheObjectWhileTrackingSearchesThenGivesUp) {
  Harness h;
  h.step();
  h.in.nav.arrived = true;
  h.step();
  h.run(3, true);
  ASSERT_EQ(h.logic.state(), MissionState::kTrack);
  h.run(6, false);  // 0.6 s without a detection > lost_time_s 0.5
  ASSERT_EQ(h.logic.state(), MissionState::kLost);
  EXPECT_EQ(h.out.arm.mode, rt::ArmCommandMode::kHold);
  h.run(41, false);  // > lost_timeout_s 4
  EXPECT_EQ(h.logic.state(), MissionState::kLostObject);
  EXPECT_STREQ(ms::outcome_of(h.logic.state()), "lost_object");
  EXPECT_EQ(h.reasons().back(), "lost_timeout");
}

TEST(MissionLogic, ALostObjectSeenAgainIsFollowedAgain) {
  Harness h;
  h.step();
  h.in.nav.arrived = true;
  h.step();
  h.run(3, true);
  h.run(6, false);
  ASSERT_EQ(h.logic.state(), MissionState::kLost);
  h.step(true);
  EXPECT_EQ(h.logic.state(), MissionState::kTrack);
  EXPECT_EQ(h.reasons().back(), "reacquired");
  EXPECT_EQ(h.out.arm.mode, rt::ArmCommandMode::kCartesian);
}

TEST(MissionLogic, NoFeasibleGraspIsUnreachable) {
  Harness h;
  h.to_choose_grasp();
  h.answer_grasp(false);
  EXPECT_EQ(h.logic.state(), MissionState::kUnreachable);
  EXPECT_EQ(h.reasons().back(), "no_feasible_grasp");
}

TEST(MissionLogic, AnObjectThatMovesAgainIsFollowedInsteadOfGrasped) {
  Harness h;
  h.to_choose_grasp();
  h.step(true, 0.05);
  EXPECT_EQ(h.logic.state(), MissionState::kTrack);
  EXPECT_EQ(h.reasons().back(), "object_moved");
}

TEST(MissionLogic, PlanningFailureEndsTheMission) {
  Harness h;
  h.to_choose_grasp();
  h.answer_grasp(true);
  h.answer_plan(false);
  EXPECT_EQ(h.logic.state(), MissionState::kPlanningFailed);
  EXPECT_STREQ(ms::outcome_of(h.logic.state()), "planning_failed");
}

TEST(MissionLogic, AnAnswerToAnOlderRequestIsIgnored) {
  Harness h;
  h.to_choose_grasp();
  h.in.grasp.seq = h.out.planning.seq - 1;  // stale
  h.in.grasp.status = rt::PlanningStatus::kFailed;
  h.step();
  EXPECT_EQ(h.logic.state(), MissionState::kChooseGrasp);
}

TEST(MissionLogic, ProtectiveStopFromAnyRunningStateHoldsTheArm) {
  Harness h;
  h.step();
  h.in.nav.arrived = true;
  h.step();
  h.run(3, true);
  ASSERT_EQ(h.logic.state(), MissionState::kTrack);
  h.in.arm.safety_mode = rt::ArmSafetyMode::kProtectiveStop;
  h.step(true);
  EXPECT_EQ(h.logic.state(), MissionState::kProtectiveStop);
  EXPECT_EQ(h.out.arm.mode, rt::ArmCommandMode::kHold);
  EXPECT_FALSE(h.out.base.active);
  h.in.arm.safety_mode = rt::ArmSafetyMode::kNormal;  // terminal: stays
  h.run(5, true);
  EXPECT_EQ(h.logic.state(), MissionState::kProtectiveStop);
  EXPECT_EQ(h.logic.events().size(), 5U);
}

TEST(MissionLogic, OperatorAbortStopsBaseAndArm) {
  Harness h;
  h.step();  // navigating
  ASSERT_TRUE(h.out.base.active);
  h.in.op.abort = true;
  h.step();
  EXPECT_EQ(h.logic.state(), MissionState::kAborted);
  EXPECT_EQ(h.reasons().back(), "operator_abort");
  EXPECT_FALSE(h.out.base.active);
  EXPECT_EQ(h.out.arm.mode, rt::ArmCommandMode::kHold);
}

TEST(MissionLogic, TimeoutEndsASearchThatNeverSeesTheObject) {
  Harness h;
  h.options.timeout_s = 3.0;
  ms::MissionLogic logic(h.model, h.frames, h.options, h.observe);
  ms::MissionInputs in = h.in;
  in.nav.arrived = true;
  for (int i = 0; i < 40; ++i) {
    in.now_ns += kPeriodNs;
    logic.step(in, h.out);
  }
  EXPECT_EQ(logic.state(), MissionState::kTimeout);
}

TEST(MissionLogic, ClosingOnNothingOrDroppingItLosesTheObject) {
  for (const bool drop_later : {false, true}) {
    Harness h;
    h.to_choose_grasp();
    h.answer_grasp(true);
    h.answer_plan(true);
    h.run(2);
    ASSERT_EQ(h.logic.state(), MissionState::kClose);
    h.in.gripper.command_seq = 1;
    h.in.gripper.command_result = rt::GripperCommandResult::kDone;
    h.in.gripper.holding = drop_later;
    h.step();
    if (drop_later) {
      ASSERT_EQ(h.logic.state(), MissionState::kLift);
      h.in.gripper.holding = false;
      h.step();
      EXPECT_EQ(h.reasons().back(), "dropped");
    } else {
      EXPECT_EQ(h.reasons().back(), "gripper_empty");
    }
    EXPECT_EQ(h.logic.state(), MissionState::kLostObject);
  }
}

TEST(MissionLogic, AnArmThatCannotFollowTheApproachIsUnreachable) {
  Harness h;
  h.to_choose_grasp();
  h.answer_grasp(true);
  h.answer_plan(true);
  h.arm_reaches = false;
  h.in.progress.seq = h.out.arm.seq;
  h.in.progress.ik_failed = true;
  h.step();
  EXPECT_EQ(h.logic.state(), MissionState::kUnreachable);
  EXPECT_EQ(h.reasons().back(), "arm_fault");
}

TEST(MissionLogic, DetectionNotConfirmedGoesBackToSearch) {
  Harness h;
  h.step();
  h.in.nav.arrived = true;
  h.step();
  h.step(true);
  ASSERT_EQ(h.logic.state(), MissionState::kDetect);
  h.object.detected = false;
  h.step(true);
  EXPECT_EQ(h.logic.state(), MissionState::kSearch);
  EXPECT_EQ(h.reasons().back(), "detection_dropped");
}

TEST(MissionLogic, NothingFoundFromTheWorkstationEndsTheSearch) {
  Harness h;
  h.step();
  h.in.nav.arrived = true;
  h.step();
  ASSERT_EQ(h.logic.state(), MissionState::kSearch);
  const int releases = static_cast<int>(h.options.search_timeout_s * 10.0);
  h.run(releases - 1);  // just short of the timeout, nothing seen
  EXPECT_EQ(h.logic.state(), MissionState::kSearch);
  h.run(2);
  EXPECT_EQ(h.logic.state(), MissionState::kLostObject);
  EXPECT_EQ(h.reasons().back(), "lost_timeout");
  EXPECT_EQ(h.out.arm.mode, rt::ArmCommandMode::kHold);
}

TEST(MissionLogic, SettledOverTheObjectIsTheFlangeNearItsFollowGoal) {
  // The arm task never reports "reached" (a goal jittering with the pose noise): the grasp is
  // chosen once the flange is within 2 mm of the goal, and not while it is 5 mm off.
  for (const double off_m : {0.005, 0.001}) {
    Harness h;
    h.arm_reaches = false;
    h.step();
    h.in.nav.arrived = true;
    h.step();
    h.run(3, true);
    ASSERT_EQ(h.logic.state(), MissionState::kTrack);
    for (int i = 0; i < 12; ++i) {
      h.in.progress.seq = h.out.arm.seq;
      h.in.progress.reached = false;
      labmm::core::robot::Pose T = ms::from_row_major(h.out.arm.T_base_flange);
      T.translation().x() += off_m;
      h.in.progress.T_base_flange = ms::to_row_major(T);
      h.step(true, 0.0);
    }
    EXPECT_EQ(h.logic.state(), off_m > 0.002 ? MissionState::kTrack : MissionState::kChooseGrasp)
        << off_m;
  }
}

TEST(MissionLogic, ABaseFaultAfterTheBaseRanHoldsTheMissionWithItsReason) {
  struct Case {
    rt::BaseMode mode;
    std::uint32_t bus_offs;  // counted by the controller, maybe already over
    const char* reason;
  };
  for (const Case& c :
       {Case{rt::BaseMode::kEstop, 0, "base_estop"}, Case{rt::BaseMode::kBusOff, 1, "base_bus_off"},
        Case{rt::BaseMode::kRunning, 1, "base_bus_off"},  // over between releases
        Case{rt::BaseMode::kStaleFeedback, 0, "base_stale_feedback"},
        Case{rt::BaseMode::kLinkDown, 0, "base_link_down"},
        Case{rt::BaseMode::kFault, 0, "base_drive_fault"}}) {
    Harness h;
    h.in.have_base = true;
    h.in.base.mode = rt::BaseMode::kConfiguring;  // start-up is no fault
    h.run(3);
    h.in.base.mode = rt::BaseMode::kRunning;
    h.run(3);
    ASSERT_EQ(h.logic.state(), MissionState::kNavigate);
    ASSERT_TRUE(h.out.base.active);
    h.in.base.mode = c.mode;
    h.in.base.bus_offs = c.bus_offs;
    h.step();
    EXPECT_EQ(h.logic.state(), MissionState::kBaseFault) << c.reason;
    EXPECT_STREQ(ms::outcome_of(h.logic.state()), "base_fault");
    EXPECT_EQ(h.reasons().back(), c.reason);
    EXPECT_FALSE(h.out.base.active);  // stops moving
    EXPECT_EQ(h.out.arm.mode, rt::ArmCommandMode::kHold);
  }
}

TEST(MissionLogic, ArmDriverEventsAfterTheStartHoldTheMission) {
  struct Case {
    std::uint32_t rt::ArmEventsMsg::*counter;
    MissionState state;
    const char* reason;
  };
  for (const Case& c :
       {Case{&rt::ArmEventsMsg::disconnects, MissionState::kArmFault, "arm_disconnected"},
        Case{&rt::ArmEventsMsg::program_stops, MissionState::kArmFault, "arm_program_stopped"},
        Case{&rt::ArmEventsMsg::protective_stops, MissionState::kProtectiveStop,
             "protective_stop"}}) {
    Harness h;
    h.in.arm_events.disconnects = 2;  // before the mission started: not the mission's fault
    h.in.arm_events.program_stops = 1;
    h.run(3);
    ASSERT_EQ(h.logic.state(), MissionState::kNavigate);
    h.in.arm_events.*c.counter += 1;
    h.step();
    EXPECT_EQ(h.logic.state(), c.state) << c.reason;
    EXPECT_EQ(h.reasons().back(), c.reason);
    EXPECT_EQ(h.out.arm.mode, rt::ArmCommandMode::kHold);
    EXPECT_FALSE(h.out.base.active);
  }
}

TEST(MissionLogic, TheOperatorsEstopAndReEnableReachTheBase) {
  Harness h;
  h.step();
  EXPECT_FALSE(h.out.base_safety.estop_pressed);
  h.in.op.estop_pressed = true;
  h.in.op.enable_requests = 3;
  h.step();
  EXPECT_TRUE(h.out.base_safety.estop_pressed);
  EXPECT_EQ(h.out.base_safety.enable_requests, 3U);
  EXPECT_EQ(h.out.base_safety.stamp_ns, h.in.now_ns);
}
