// The UR driver against the UR emulator, in memory, in lock-step virtual time.
#include <gtest/gtest.h>

#include <cmath>

#include "labmm/core/robot/forward_kinematics.hpp"
#include "labmm/drivers/ur/calibrated_arm_model.hpp"
#include "labmm/test/test_options.hpp"
#include "sim_rig.hpp"

namespace {

using labmm::core::runtime::ArmControlMode;
using labmm::core::runtime::ArmEventKind;
using labmm::core::runtime::ArmEventMsg;
using labmm::core::runtime::ArmSafetyMode;
using labmm::core::runtime::ArmSetpointMsg;
using labmm::drivers::sim::ExternalControlRunner;
using labmm::test::SimRig;

bool saw_event(SimRig& rig, ArmEventKind kind) {
  ArmEventMsg e;
  bool seen = false;
  while (rig.driver->pop_event(e)) {
    seen = seen || e.kind == kind;
  }
  return seen;
}

// A smooth servoj target around the arm's start pose, computed from the driver's state.
ArmSetpointMsg wave(const SimRig& rig, const std::array<double, 6>& q0, double t_s) {
  ArmSetpointMsg sp;
  sp.mode = ArmControlMode::kServoj;
  sp.resume_count = rig.driver->state().resume_count;
  sp.q_rad = q0;
  for (std::size_t i = 0; i < 6; ++i) {
    sp.q_rad[i] += 0.3 * std::sin(0.5 * t_s + static_cast<double>(i));
    sp.q_rad[i] -= 0.3 * std::sin(static_cast<double>(i));
  }
  return sp;
}

TEST(UrDriverEmulator, PowersOnArmsAndStreamsFromAPoweredOffController) {
  SimRig rig(/*start_running=*/false);
  ASSERT_TRUE(rig.run_until([&] { return rig.driver->state().control_connected; }, 5000));
  EXPECT_EQ(rig.driver->rtde().rate_hz(), 500.0);
  EXPECT_EQ(rig.driver->rtde().protocol(), 2);
  EXPECT_TRUE(rig.driver->primary().has_config());
  EXPECT_TRUE(rig.driver->primary().has_kinematics());
  EXPECT_NEAR(rig.driver->primary().config().dh_a_m[1], -0.425, 1e-12);
  EXPECT_EQ(rig.driver->state().robot_mode, labmm::core::runtime::ArmRobotMode::kRunning);
  EXPECT_EQ(rig.driver->state().resume_count, 1U);
  EXPECT_TRUE(saw_event(rig, ArmEventKind::kResumed));
  // The model built from the reported KinematicsInfo reproduces the controller's TCP pose.
  const auto nominal = labmm::core::robot::ur5e_model();
  const auto model =
      labmm::drivers::ur::calibrated_arm_model(nominal, rig.driver->primary().kinematics());
  labmm::core::robot::Joints q;
  for (int i = 0; i < 6; ++i) {
    q[i] = rig.driver->state().q_rad[static_cast<std::size_t>(i)];
  }
  const auto t = labmm::core::robot::fk_flange(model, q);
  const auto& p = rig.driver->state().tcp_pose;
  EXPECT_NEAR(t.translation().x(), p[0], 1e-9);
  EXPECT_NEAR(t.translation().y(), p[1], 1e-9);
  EXPECT_NEAR(t.translation().z(), p[2], 1e-9);
  EXPECT_GT(std::abs(p[0]) + std::abs(p[1]) + std::abs(p[2]), 0.1);
}

TEST(UrDriverEmulator, ServojAt500HzFor60sVirtualMissesNoCycle) {
  SimRig rig;
  ASSERT_TRUE(rig.run_until([&] { return rig.driver->state().control_connected; }, 2000));
  rig.frame();
  const auto q0 = rig.driver->state().q_rad;
  const std::uint64_t cmd0 = rig.emulator->runner().commands_received();
  const std::uint64_t cyc0 = rig.emulator->cycles();
  const int frames = static_cast<int>(labmm::test::case_count(30000));  // 60 s at 500 Hz
  double max_err = 0.0;
  for (int k = 0; k < frames; ++k) {
    const double t = k * 0.002;
    const auto sp = wave(rig, q0, t);
    rig.driver->set_setpoint(sp);
    rig.frame();
    if (k > 100) {
      for (std::size_t i = 0; i < 6; ++i) {
        max_err = std::max(max_err, std::abs(rig.emulator->model().q()[i] - sp.q_rad[i]));
      }
    }
  }
  const std::uint64_t commands = rig.emulator->runner().commands_received() - cmd0;
  const std::uint64_t cycles = rig.emulator->cycles() - cyc0;
  EXPECT_EQ(cycles, static_cast<std::uint64_t>(frames));
  EXPECT_EQ(commands, cycles) << "missed cycles: " << (cycles - commands);
  EXPECT_EQ(rig.emulator->runner().state(), ExternalControlRunner::State::kRunning);
  EXPECT_EQ(rig.emulator->model().protective_stops(), 0U);
  EXPECT_EQ(rig.driver->state().skipped_packages, 0U);
  EXPECT_LT(max_err, 0.01);  // servoj tracks a 0.15 rad/s wave within 10 mrad
}

TEST(UrDriverEmulator, DriverStallMakesTheScriptHaltWithStopj) {
  SimRig rig;
  ASSERT_TRUE(rig.run_until([&] { return rig.driver->state().control_connected; }, 2000));
  // Move, so that a halt has something to stop.
  const auto q0 = rig.driver->state().q_rad;
  for (int k = 0; k < 500; ++k) {
    auto sp = wave(rig, q0, k * 0.002);
    for (std::size_t i = 0; i < 6; ++i) {
      sp.q_rad[i] = q0[i] + 0.5 * k * 0.002;  // 0.5 rad/s on every joint
    }
    rig.driver->set_setpoint(sp);
    rig.frame();
  }
  ASSERT_GT(std::abs(rig.emulator->model().qd()[0]), 0.4);
  // The driver stops stepping; the controller keeps running.
  for (int k = 0; k < 15; ++k) {  // 30 ms > the 20 ms read timeout
    rig.frame(/*driver_runs=*/false);
  }
  EXPECT_EQ(rig.emulator->runner().state(), ExternalControlRunner::State::kHalted);
  EXPECT_EQ(rig.emulator->runner().halt_reason(),
            "Socket timed out waiting for command on reverse_socket");
  EXPECT_EQ(rig.emulator->runner().timeouts(), 1U);
  for (int k = 0; k < 200; ++k) {
    rig.frame(false);
  }
  for (double v : rig.emulator->model().qd()) {
    EXPECT_EQ(v, 0.0);  // stopj(4.0) brought the arm to rest
  }
  // The driver comes back: it sees the program gone, re-sends it and re-arms from the actual
  // joints (the arm has moved since its last command).
  const auto resumes = rig.driver->state().resume_count;
  ASSERT_TRUE(rig.run_until([&] { return !rig.driver->state().control_connected; }, 10));
  ASSERT_TRUE(rig.run_until([&] { return rig.driver->state().control_connected; }, 1500));
  EXPECT_EQ(rig.driver->state().resume_count, resumes + 1);
  EXPECT_EQ(rig.emulator->runner().state(), ExternalControlRunner::State::kRunning);
}

TEST(UrDriverEmulator, ReconnectsWithin1sOfTheControllerComingBackAndRearms) {
  SimRig rig;
  ASSERT_TRUE(rig.run_until([&] { return rig.driver->state().control_connected; }, 2000));
  const auto resumes = rig.driver->state().resume_count;
  rig.link.shutdown_robot();  // the controller goes away for 3 s
  for (int k = 0; k < 1500; ++k) {
    rig.frame(true, false);
  }
  EXPECT_FALSE(rig.driver->state().rtde_connected);
  EXPECT_TRUE(saw_event(rig, ArmEventKind::kDisconnected));
  rig.restart_emulator();
  const std::int64_t back_ns = rig.now_ns;
  ASSERT_TRUE(rig.run_until([&] { return rig.driver->state().control_connected; }, 1000));
  const double rearm_s = static_cast<double>(rig.now_ns - back_ns) * 1e-9;
  EXPECT_LT(rearm_s, 1.0);
  EXPECT_EQ(rig.driver->state().resume_count, resumes + 1);
  // Re-armed from the actual joints: the first command equals where the arm is.
  rig.frame();
  const auto& target = rig.emulator->model().target_q();
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_NEAR(target[i], rig.driver->state().q_rad[i], 1e-5);
  }
  std::printf("re-armed %.3f s after the controller came back\n", rearm_s);
}

TEST(UrDriverEmulator, ProtectiveStopIsReportedAndResumeStartsFromActualJoints) {
  labmm::drivers::ur::UrDriverConfig cfg;
  cfg.max_joint_speed_rad_s = 10.0;  // let an over-speed setpoint through to the controller
  cfg.max_joint_accel_rad_s2 = 1e6;
  cfg.max_servo_lead_rad = 0.0;  // and do not bound its lead over the measured joints
  SimRig rig(true, cfg);
  ASSERT_TRUE(rig.run_until([&] { return rig.driver->state().control_connected; }, 2000));
  auto sp = wave(rig, rig.driver->state().q_rad, 0.0);
  for (int k = 0; k < 50 && rig.driver->state().safety_mode == ArmSafetyMode::kNormal; ++k) {
    sp.q_rad[0] += 0.012;  // 6 rad/s: over the 3.14 rad/s joint limit
    rig.driver->set_setpoint(sp);
    rig.frame();
  }
  ASSERT_TRUE(rig.run_until(
      [&] { return rig.driver->state().safety_mode == ArmSafetyMode::kProtectiveStop; }, 50));
  EXPECT_TRUE(saw_event(rig, ArmEventKind::kProtectiveStop));
  ASSERT_TRUE(rig.run_until([&] { return !rig.driver->state().control_connected; }, 50));
  auto stale = sp;  // the task still holds its old (far) target
  stale.q_rad[0] += 0.5;
  rig.emulator->on_dashboard("unlock protective stop");
  const auto resumes = rig.driver->state().resume_count;
  ASSERT_TRUE(rig.run_until(
      [&] {
        rig.driver->set_setpoint(stale);
        return rig.driver->state().control_connected;
      },
      2000));
  EXPECT_EQ(rig.driver->state().resume_count, resumes + 1);
  for (int k = 0; k < 100; ++k) {
    rig.driver->set_setpoint(stale);  // stale resume_count: ignored, the arm holds
    rig.frame();
  }
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_NEAR(rig.emulator->model().q()[i], rig.driver->state().q_rad[i], 1e-3);
  }
  EXPECT_GT(std::abs(rig.emulator->model().q()[0] - stale.q_rad[0]), 0.05);  // no snap-back
  EXPECT_EQ(rig.emulator->model().safety_mode(), ArmSafetyMode::kNormal);
}

// The same over-speed setpoints with the servo lead bounded (the default): the driver never lets
// the target run more than max_servo_lead_rad ahead of the measured joint, so the controller sees
// at most its own top speed, raises no protective stop, and the joint still moves.
TEST(UrDriverEmulator, BoundedServoLeadKeepsAnOverSpeedTargetFromStoppingTheArm) {
  labmm::drivers::ur::UrDriverConfig cfg;
  cfg.max_joint_speed_rad_s = 10.0;
  cfg.max_joint_accel_rad_s2 = 1e6;
  SimRig rig(true, cfg);
  ASSERT_TRUE(rig.run_until([&] { return rig.driver->state().control_connected; }, 2000));
  auto sp = wave(rig, rig.driver->state().q_rad, 0.0);
  const double q0 = rig.driver->state().q_rad[0];
  for (int k = 0; k < 50; ++k) {
    sp.q_rad[0] += 0.012;  // 6 rad/s asked
    rig.driver->set_setpoint(sp);
    rig.frame();
    const double lead = rig.emulator->model().target_q()[0] - rig.emulator->model().q()[0];
    EXPECT_LE(std::abs(lead), cfg.max_servo_lead_rad + 0.02) << "frame " << k;
  }
  EXPECT_EQ(rig.emulator->model().safety_mode(), ArmSafetyMode::kNormal);
  EXPECT_EQ(rig.emulator->model().protective_stops(), 0u);
  EXPECT_GT(rig.driver->state().q_rad[0] - q0, 0.1);  // it moved, at the speed it can
  EXPECT_GT(rig.driver->limited_setpoints(), 0u);
}

TEST(UrDriverEmulator, RtdeInputInUseIsAClearError) {
  SimRig rig;
  rig.emulator->rtde().reserve_input("speed_slider_mask");
  for (int k = 0; k < 200; ++k) {
    rig.frame();
  }
  EXPECT_EQ(rig.driver->last_error(), labmm::drivers::ur::RtdeError::kInputInUse);
  EXPECT_TRUE(saw_event(rig, ArmEventKind::kRtdeInputInUse));
  EXPECT_FALSE(rig.driver->state().control_connected);
}

TEST(UrDriverEmulator, UnreachableControllerIsReportedAndRetriedWithBoundedBackoff) {
  SimRig rig;
  for (int k = 0; k < 1000; ++k) {
    rig.frame(true, false);  // the emulator never listens
  }
  EXPECT_EQ(rig.driver->last_error(), labmm::drivers::ur::RtdeError::kRefused);
  EXPECT_TRUE(saw_event(rig, ArmEventKind::kUnreachable));
  // 2 s with a backoff bounded by 0.4 s: at least 5 attempts.
  EXPECT_GE(rig.driver->reconnects(), 5U);
  EXPECT_LE(rig.driver->reconnects(), 40U);
}

TEST(UrDriverEmulator, SpeedSliderInputReachesTheController) {
  SimRig rig;
  ASSERT_TRUE(rig.run_until([&] { return rig.driver->state().control_connected; }, 2000));
  ASSERT_TRUE(rig.driver->set_speed_fraction(0.25));
  rig.frame();
  rig.frame();
  EXPECT_DOUBLE_EQ(rig.emulator->io().speed_slider_fraction, 0.25);
  ASSERT_TRUE(rig.run_until([&] { return rig.driver->state().speed_scaling == 0.25; }, 10));
}

}  // namespace

namespace {

TEST(UrDriverEmulator, ForwardedTrajectoryRunsToTheLastPointAndReportsSuccess) {
  SimRig rig;
  ASSERT_TRUE(rig.run_until([&] { return rig.driver->state().control_connected; }, 2000));
  const auto q0 = rig.driver->state().q_rad;
  std::array<labmm::drivers::ur::control::TrajectoryPoint, 3> pts{};
  for (std::size_t i = 0; i < pts.size(); ++i) {
    pts[i].target = q0;
    pts[i].target[0] = q0[0] + 0.1 * static_cast<double>(i + 1);
    pts[i].duration_s = 0.5;
    pts[i].motion_type = 0;  // MOVEJ
  }
  ASSERT_TRUE(rig.driver->start_trajectory(pts));
  EXPECT_TRUE(rig.driver->trajectory_running());
  bool done = false;
  std::int32_t result = -1;
  for (int k = 0; k < 1500 && !done; ++k) {
    rig.frame();
    ArmEventMsg e;
    while (rig.driver->pop_event(e)) {
      if (e.kind == ArmEventKind::kTrajectoryDone) {
        done = true;
        result = e.value;
      }
    }
  }
  ASSERT_TRUE(done);
  EXPECT_EQ(result, 0);  // SUCCESS
  EXPECT_EQ(rig.emulator->runner().trajectories_done(), 1U);
  EXPECT_NEAR(rig.emulator->model().q()[0], q0[0] + 0.3, 0.01);
  EXPECT_FALSE(rig.driver->trajectory_running());
  EXPECT_EQ(rig.emulator->runner().state(), ExternalControlRunner::State::kRunning);
}

TEST(UrDriverEmulator, ScriptCommandsReachTheProgram) {
  SimRig rig;
  ASSERT_TRUE(rig.run_until([&] { return rig.driver->state().control_connected; }, 2000));
  labmm::drivers::ur::control::ScriptCommand c;
  c.command = 1;  // set_payload
  c.args[0] = 1.5;
  ASSERT_TRUE(rig.driver->send_script_command(c));
  c.command = 0;  // zero_ftsensor
  ASSERT_TRUE(rig.driver->send_script_command(c));
  rig.frame();
  EXPECT_EQ(rig.emulator->runner().script_commands(), 2U);
}

TEST(UrDriverEmulator, UrcapPlayFetchesTheProgramFromTheScriptSender) {
  labmm::drivers::ur::UrDriverConfig cfg;
  cfg.headless = false;
  SimRig rig(true, cfg);
  rig.emu_config.script_sender_host = "127.0.0.1";
  rig.emu_config.script_sender_port = labmm::drivers::sim::MemoryLink::kScriptSenderPort;
  rig.restart_emulator();
  for (int k = 0; k < 300; ++k) {
    rig.frame();
  }
  EXPECT_FALSE(rig.driver->state().control_connected);  // not headless: nothing sent on 30001
  EXPECT_EQ(rig.emulator->on_dashboard("play"), "Starting program");
  ASSERT_TRUE(rig.run_until([&] { return rig.driver->state().control_connected; }, 1000));
  EXPECT_EQ(rig.emulator->runner().state(), ExternalControlRunner::State::kRunning);
}

}  // namespace
