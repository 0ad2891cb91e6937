// The trajectory interface as UR's program executes it: points given by a duration, by a
// velocity and an acceleration (no duration), cubic and quintic spline points, Cartesian points
// refused with FAILURE, a finite trajectory and a stream (STREAM_START ... STREAM_END) each
// ending with its result on the trajectory socket.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <optional>

#include "labmm/drivers/sim/ur_emulator/memory_link.hpp"
#include "labmm/drivers/sim/ur_emulator/trajectory_executor.hpp"
#include "labmm/drivers/sim/ur_emulator/ur_emulator.hpp"
#include "labmm/drivers/ur/control_codec.hpp"
#include "labmm/drivers/ur/external_control_script.hpp"

namespace {
using namespace labmm::drivers::sim;
namespace control = labmm::drivers::ur::control;
using control::TrajectoryResult;
using labmm::core::runtime::IoStatus;

constexpr double kDt = 0.002;

control::TrajectoryPoint movej(const Joints& q, double t, double v = 0.0, double a = 0.0) {
  control::TrajectoryPoint p;
  p.target = q;
  p.duration_s = t;
  p.block3 = {v, a, 0, 0, 0, 0};
  p.motion_type = 0;
  return p;
}

// Runs the executor until it ends: its result and how long it took.
std::pair<std::optional<TrajectoryResult>, double> run(TrajectoryExecutor& e, Joints& q,
                                                       double max_s = 20.0) {
  for (int k = 1; k < static_cast<int>(max_s / kDt); ++k) {
    if (const auto r = e.step(kDt, q)) {
      return {r, k * kDt};
    }
  }
  return {std::nullopt, max_s};
}

TEST(TrajectoryPoints, ADurationIsHowLongThePointTakes) {
  TrajectoryExecutor e;
  e.start(1, Joints{});
  e.push(movej({1.0, 0, 0, 0, 0, 0}, 2.0));
  Joints q{};
  const auto [r, t] = run(e, q);
  EXPECT_EQ(r, TrajectoryResult::kSuccess);
  EXPECT_NEAR(t, 2.0, 2 * kDt);
  EXPECT_NEAR(q[0], 1.0, 1e-12);
}

TEST(TrajectoryPoints, VelocityAndAccelerationWithoutADurationMakeAProfile) {
  TrajectoryExecutor e;
  e.start(1, Joints{});
  // 1 rad at 0.5 rad/s and 1 rad/s²: 0.5 s up, 1.5 s cruise, 0.5 s down = 2.5 s (not a step).
  e.push(movej({0, 1.0, 0, 0, 0, 0.5}, 0.0, 0.5, 1.0));
  Joints q{};
  Joints prev{};
  double max_speed = 0.0;
  std::optional<TrajectoryResult> r;
  double t = 0.0;
  while (!r && t < 10.0) {
    r = e.step(kDt, q);
    t += kDt;
    max_speed = std::max(max_speed, std::abs(q[1] - prev[1]) / kDt);
    prev = q;
  }
  EXPECT_EQ(r, TrajectoryResult::kSuccess);
  EXPECT_NEAR(t, 2.5, 2 * kDt);
  EXPECT_NEAR(max_speed, 0.5, 0.01);
  EXPECT_NEAR(q[1], 1.0, 1e-12);
  EXPECT_NEAR(q[5], 0.5, 1e-12);  // the other joints arrive with the leading one
}

TEST(TrajectoryPoints, NeitherDurationNorSpeedUsesTheControllerDefaults) {
  TrajectoryExecutor e;
  e.start(1, Joints{});
  e.push(movej({2.1, 0, 0, 0, 0, 0}, 0.0));  // 1.05 rad/s, 1.4 rad/s²: 2.75 s
  Joints q{};
  const auto [r, t] = run(e, q);
  EXPECT_EQ(r, TrajectoryResult::kSuccess);
  EXPECT_NEAR(t, 2.1 / 1.05 + 1.05 / 1.4, 2 * kDt);
}

TEST(TrajectoryPoints, SplinePointsMeetTheirPositionsAndVelocities) {
  TrajectoryExecutor e;
  e.start(2, Joints{});
  control::TrajectoryPoint cubic;
  cubic.motion_type = 51;
  cubic.blend_radius_m = 1;  // cubic
  cubic.target = {0.5, 0, 0, 0, 0, 0};
  cubic.block2 = {0.5, 0, 0, 0, 0, 0};
  cubic.duration_s = 1.0;
  control::TrajectoryPoint quintic = cubic;
  quintic.blend_radius_m = 2;  // quintic
  quintic.target = {1.0, 0.2, 0, 0, 0, 0};
  quintic.block2 = {};
  quintic.block3 = {};
  e.push(cubic);
  e.push(quintic);
  Joints q{};
  Joints prev{};
  double t = 0.0;
  double v_at_1s = 0.0;
  std::optional<TrajectoryResult> r;
  while (!r && t < 10.0) {
    r = e.step(kDt, q);
    t += kDt;
    if (std::abs(t - 1.0) < kDt / 2) {
      v_at_1s = (q[0] - prev[0]) / kDt;
      EXPECT_NEAR(q[0], 0.5, 1e-9);
    }
    prev = q;
  }
  EXPECT_EQ(r, TrajectoryResult::kSuccess);
  EXPECT_NEAR(v_at_1s, 0.5, 0.01);
  EXPECT_NEAR(t, 2.0, 3 * kDt);
  EXPECT_NEAR(q[0], 1.0, 1e-9);
  EXPECT_NEAR(q[1], 0.2, 1e-9);
}

TEST(TrajectoryPoints, CartesianPointsAndUnknownSplinesFail) {
  for (std::int32_t type : {1, 2, 3, 6}) {
    TrajectoryExecutor e;
    e.start(1, Joints{});
    auto p = movej({0.1, 0, 0, 0, 0, 0}, 1.0);
    p.motion_type = type;
    e.push(p);
    Joints q{};
    EXPECT_EQ(run(e, q).first, TrajectoryResult::kFailure) << type;
  }
  TrajectoryExecutor e;
  e.start(1, Joints{});
  control::TrajectoryPoint s;
  s.motion_type = 51;
  s.blend_radius_m = 7;
  s.duration_s = 1.0;
  e.push(s);
  Joints q{};
  EXPECT_EQ(run(e, q).first, TrajectoryResult::kFailure);
}

TEST(TrajectoryPoints, AMissingPointFailsAfterHalfASecond) {
  TrajectoryExecutor e;
  e.start(2, Joints{});
  e.push(movej({0.1, 0, 0, 0, 0, 0}, 0.1));
  Joints q{};
  const auto [r, t] = run(e, q);
  EXPECT_EQ(r, TrajectoryResult::kFailure);
  EXPECT_NEAR(t, 0.1 + 0.5, 3 * kDt);
  EXPECT_EQ(e.failure(), "Receiving trajectory point failed!");
}

// A plant that touches something when the test says so.
class TouchPlant final : public ArmPlant {
 public:
  void step(const Joints& qd_cmd, double dt_s, Joints& q, Joints& qd) override {
    ideal_.step(qd_cmd, dt_s, q, qd);
  }
  bool tool_in_contact() const override { return touching; }
  bool touching = false;

 private:
  IdealPlant ideal_;
};

// The emulated external-control program, its PC side played by the test on the in-memory ports.
struct ProgramRig {
  ProgramRig() : emu(config(), link.emulator_streams(), &plant) {
    for (auto* s :
         {&link.reverse.server(), &link.trajectory.server(), &link.script_command.server()}) {
      s->open_step();
    }
    labmm::drivers::ur::ExternalControlScriptParams params;
    params.reverse_port = MemoryLink::kReversePort;
    params.trajectory_port = MemoryLink::kTrajectoryPort;
    params.script_command_port = MemoryLink::kScriptCommandPort;
    emu.step(t);
    emu.on_program("externalControl", labmm::drivers::ur::external_control_program(params));
    for (int i = 0; i < 50 && emu.runner().state() != ExternalControlRunner::State::kRunning; ++i) {
      cycle();
    }
  }
  static UrEmulatorConfig config() {
    UrEmulatorConfig cfg;
    cfg.start_running = true;
    return cfg;
  }
  void cycle() {
    t += 2'000'000;
    emu.step(t);
  }
  void keepalive(control::ControlMode mode = control::ControlMode::kIdle) {
    control::ReverseMessage m;
    m.read_timeout_ms = 200;
    m.mode = mode;
    std::array<std::byte, control::kReverseBytes> out{};
    link.reverse.server().write_some(
        std::span<const std::byte>(out).first(control::write_reverse(out, m)));
  }
  void command(std::int32_t id, std::array<double, 27> args = {}) {
    control::ScriptCommand c;
    c.command = id;
    c.args = args;
    std::array<std::byte, control::kScriptCommandBytes> out{};
    link.script_command.server().write_some(
        std::span<const std::byte>(out).first(control::write_script_command(out, c)));
  }
  std::optional<std::int32_t> command_result() {
    std::array<std::byte, 4> in{};
    if (link.script_command.server().read_some(in).status != IoStatus::kOk) {
      return std::nullopt;
    }
    return control::parse_result(in);
  }
  MemoryLink link;
  TouchPlant plant;
  UrEmulator emu;
  std::int64_t t = 0;
};

TEST(ScriptCommands, PayloadAndTcpOffsetTakeEffect) {
  ProgramRig rig;
  ASSERT_EQ(rig.emu.runner().state(), ExternalControlRunner::State::kRunning);
  const Joints flange = rig.emu.io().tcp_pose;
  rig.command(1, {1.5, 0.0, 0.0, 0.05});            // set_payload(1.5 kg, cog 5 cm along z)
  rig.command(10, {0.0, 0.0, 0.1, 0.0, 0.0, 0.0});  // set_tcp(p[0, 0, 0.1, 0, 0, 0])
  for (int i = 0; i < 3; ++i) {
    rig.keepalive();
    rig.cycle();
  }
  EXPECT_DOUBLE_EQ(rig.emu.io().payload_kg, 1.5);
  EXPECT_DOUBLE_EQ(rig.emu.io().payload_cog_m[2], 0.05);
  const Joints tcp = rig.emu.io().tcp_pose;
  const double moved = std::hypot(tcp[0] - flange[0], tcp[1] - flange[1], tcp[2] - flange[2]);
  EXPECT_NEAR(moved, 0.1, 1e-9) << "actual_TCP_pose ignores the TCP offset";
}

TEST(ScriptCommands, ToolContactIsReportedFromTheSimulatedContact) {
  ProgramRig rig;
  ASSERT_EQ(rig.emu.runner().state(), ExternalControlRunner::State::kRunning);
  rig.command(5);  // start tool contact
  for (int i = 0; i < 5; ++i) {
    rig.keepalive(control::ControlMode::kSpeedj);
    rig.cycle();
  }
  EXPECT_FALSE(rig.command_result().has_value());
  rig.plant.touching = true;
  std::optional<std::int32_t> r;
  for (int i = 0; i < 5 && !r; ++i) {
    rig.keepalive(control::ControlMode::kSpeedj);
    rig.cycle();
    r = rig.command_result();
  }
  ASSERT_TRUE(r.has_value()) << "no tool contact result";
  EXPECT_EQ(*r, 0);  // UNTIL_TOOL_CONTACT_RESULT_SUCCESS
  EXPECT_EQ(rig.emu.runner().mode(), control::ControlMode::kToolInContact);
  rig.command(6);  // end tool contact: no CANCELED after a contact
  rig.cycle();
  EXPECT_FALSE(rig.command_result().has_value());
}

TEST(ScriptCommands, EndingToolContactWithoutContactIsCanceled) {
  ProgramRig rig;
  ASSERT_EQ(rig.emu.runner().state(), ExternalControlRunner::State::kRunning);
  rig.command(5);
  rig.keepalive();
  rig.cycle();
  rig.command(6);
  rig.keepalive();
  rig.cycle();
  const auto r = rig.command_result();
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(*r, 1);  // UNTIL_TOOL_CONTACT_RESULT_CANCELED
}

// The emulated program over the in-memory PC ports: a streamed trajectory ends with SUCCESS.
TEST(TrajectoryStream, AStreamEndsWithItsResult) {
  ProgramRig r;
  auto& emu = r.emu;
  auto& link = r.link;
  auto cycle = [&] { r.cycle(); };
  ASSERT_EQ(emu.runner().state(), ExternalControlRunner::State::kRunning)
      << (emu.log().empty() ? std::string("(empty log)") : emu.log().back());
  auto& rev = link.reverse.server();
  auto& traj = link.trajectory.server();
  auto forward = [&](control::TrajectoryAction action, int count) {
    control::ReverseMessage m;
    m.read_timeout_ms = 200;
    m.mode = control::ControlMode::kForward;
    m.values[0] = static_cast<double>(action);
    m.values[1] = count;
    std::array<std::byte, control::kReverseBytes> out{};
    rev.write_some(std::span<const std::byte>(out).first(control::write_reverse(out, m)));
  };
  const Joints home = emu.model().q();
  auto point = [&](double q0) {
    std::array<std::byte, control::kTrajectoryPointBytes> out{};
    Joints target = home;
    target[0] = q0;
    const auto p = movej(target, 0.05);
    traj.write_some(std::span<const std::byte>(out).first(control::write_trajectory_point(out, p)));
  };
  const double q_start = home[0];
  forward(control::TrajectoryAction::kStreamStart, 0);
  std::optional<std::int32_t> result;
  for (int k = 0; k < 400 && !result; ++k) {
    if (k < 10) {
      point(q_start + 0.01 * (k + 1));  // one point per cycle, the client streaming as it plans
    }
    forward(k == 20 ? control::TrajectoryAction::kStreamEnd : control::TrajectoryAction::kNoop,
            k == 20 ? 10 : 0);
    cycle();
    std::array<std::byte, 4> in{};
    if (traj.read_some(in).status == IoStatus::kOk) {
      result = control::parse_result(in);
    }
  }
  ASSERT_TRUE(result.has_value()) << "no result after STREAM_END; runner "
                                  << static_cast<int>(emu.runner().state()) << " "
                                  << emu.runner().halt_reason() << " q0 "
                                  << emu.model().q()[0] - q_start;
  EXPECT_EQ(*result, static_cast<std::int32_t>(TrajectoryResult::kSuccess));
  EXPECT_NEAR(emu.model().q()[0], q_start + 0.10, 0.01);
}

// Over the emulated program: a point given by velocity and acceleration moves the arm along its
// profile (no instant step, no protective stop) and ends with SUCCESS.
TEST(TrajectoryStream, AVelocityPointOverTheProgramFollowsItsProfile) {
  ProgramRig r;
  ASSERT_EQ(r.emu.runner().state(), ExternalControlRunner::State::kRunning);
  auto& rev = r.link.reverse.server();
  auto& traj = r.link.trajectory.server();
  auto forward = [&](control::TrajectoryAction action, int count) {
    control::ReverseMessage m;
    m.read_timeout_ms = 200;
    m.mode = control::ControlMode::kForward;
    m.values[0] = static_cast<double>(action);
    m.values[1] = count;
    std::array<std::byte, control::kReverseBytes> out{};
    rev.write_some(std::span<const std::byte>(out).first(control::write_reverse(out, m)));
  };
  Joints target = r.emu.model().q();
  const double start = target[0];
  target[0] += 0.5;  // 0.5 rad at 0.5 rad/s, 1 rad/s²: 1.5 s
  std::array<std::byte, control::kTrajectoryPointBytes> out{};
  traj.write_some(std::span<const std::byte>(out).first(
      control::write_trajectory_point(out, movej(target, 0.0, 0.5, 1.0))));
  forward(control::TrajectoryAction::kStart, 1);
  std::optional<std::int32_t> result;
  int cycles = 0;
  double halfway_q = 0.0;
  for (; cycles < 2000 && !result; ++cycles) {
    forward(control::TrajectoryAction::kNoop, 0);
    r.cycle();
    if (cycles == 375) {
      halfway_q = r.emu.model().q()[0] - start;  // 0.75 s: mid-profile
    }
    std::array<std::byte, 4> in{};
    if (traj.read_some(in).status == IoStatus::kOk) {
      result = control::parse_result(in);
    }
  }
  ASSERT_TRUE(result.has_value());
  EXPECT_EQ(*result, static_cast<std::int32_t>(TrajectoryResult::kSuccess));
  EXPECT_EQ(r.emu.model().protective_stops(), 0U);
  EXPECT_NEAR(cycles * 0.002, 1.5, 0.05);
  EXPECT_NEAR(halfway_q, 0.25, 0.02);
  EXPECT_NEAR(r.emu.model().q()[0] - start, 0.5, 0.01);
}

}  // namespace
