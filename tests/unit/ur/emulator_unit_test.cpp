// Emulator pieces on their own: script reassembly, external-control recognition, dashboard
// replies, the joint model's limits, and the in-memory channel.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "labmm/core/runtime/hal/memory_byte_stream.hpp"
#include "labmm/drivers/sim/ur_emulator/external_control_params.hpp"
#include "labmm/drivers/sim/ur_emulator/joint_model.hpp"
#include "labmm/drivers/sim/ur_emulator/memory_link.hpp"
#include "labmm/drivers/sim/ur_emulator/nominal_kinematics.hpp"
#include "labmm/drivers/sim/ur_emulator/script_sink.hpp"
#include "labmm/drivers/sim/ur_emulator/ur_emulator.hpp"
#include "labmm/drivers/ur/external_control_script.hpp"

namespace {
using namespace labmm::drivers::sim;
using labmm::core::runtime::ArmRobotMode;
using labmm::core::runtime::ArmSafetyMode;
using labmm::core::runtime::IoStatus;
using labmm::core::runtime::OpenStatus;

struct Recorder : ScriptSink {
  std::vector<std::string> commands;
  std::vector<std::string> programs;
  void on_script_command(std::string_view l) override { commands.emplace_back(l); }
  void on_program(std::string name, std::string) override { programs.push_back(std::move(name)); }
};

TEST(ScriptAssembler, SplitsCommandsInOneReadAndJoinsSegments) {
  Recorder r;
  ScriptAssembler a(r);
  const std::string both = "stop program\nset robotmode run\n";
  ASSERT_EQ(both.size(), 31U);
  a.feed(both);
  ASSERT_EQ(r.commands.size(), 2U);
  EXPECT_EQ(r.commands[1], "set robotmode run");
  const std::string prog = labmm::drivers::ur::headless_upload({});
  for (std::size_t i = 0; i < prog.size(); i += 7) {  // 7-byte TCP segments
    a.feed(std::string_view(prog).substr(i, 7));
  }
  EXPECT_EQ(r.commands.size(), 3U);
  ASSERT_EQ(r.programs.size(), 1U);
  EXPECT_EQ(r.programs[0], "externalControl");
}

TEST(ExternalControlParams, ReadsHostPortsAndServoParametersFromTheTemplate) {
  labmm::drivers::ur::ExternalControlScriptParams p;
  p.pc_host = "192.168.1.2";
  p.reverse_port = 51001;
  p.trajectory_port = 51003;
  p.script_command_port = 51004;
  p.steptime_s = 0.008;
  p.servoj_lookahead_s = 0.1;
  p.servoj_gain = 500;
  const auto e = parse_external_control(labmm::drivers::ur::external_control_program(p));
  ASSERT_TRUE(e);
  EXPECT_EQ(e->host, "192.168.1.2");
  EXPECT_EQ(e->reverse_port, 51001);
  EXPECT_EQ(e->trajectory_port, 51003);
  EXPECT_EQ(e->script_command_port, 51004);
  EXPECT_DOUBLE_EQ(e->steptime_s, 0.008);
  EXPECT_DOUBLE_EQ(e->lookahead_s, 0.1);
  EXPECT_DOUBLE_EQ(e->gain, 500.0);
}

TEST(ExternalControlParams, AcceptsPlainSocketOpenAndRejectsIncompletePrograms) {
  const std::string prog =
      "def externalControl():\n  socket_open(\"10.0.0.1\", 50001, \"reverse_socket\")\n"
      "  socket_open(\"10.0.0.1\", 50003, \"trajectory_socket\")\n"
      "  socket_open(\"10.0.0.1\", 50004, \"script_command_socket\")\nend\n";
  const auto e = parse_external_control(prog);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->reverse_port, 50001);
  EXPECT_FALSE(
      parse_external_control("def p():\n  socket_open(\"h\", 1, \"reverse_socket\")\nend\n"));
}

TEST(Kinematics, FlangePoseAtZeroIsTheKnownUr5ePose) {
  // UR5e at q = 0: the arm stretched along -x; flange at (-(a2 + a3), -(d4 + d6), d1 - d5).
  const auto p = flange_pose(ArmModel::kUr5e, {0, 0, 0, 0, 0, 0});
  EXPECT_NEAR(p[0], -0.8172, 1e-9);
  EXPECT_NEAR(p[1], -0.2329, 1e-9);
  EXPECT_NEAR(p[2], 0.0628, 1e-9);
  EXPECT_NEAR(nominal_dh(ArmModel::kUr5).d_m[0], 0.089159, 1e-9);
}

TEST(JointModel, PowerBrakeAndProtectiveStopOnOverSpeed) {
  JointModel m(ArmModel::kUr5e);
  EXPECT_EQ(m.robot_mode(), ArmRobotMode::kPowerOff);
  m.power_on();
  for (int i = 0; i < 200; ++i) {
    m.step(0.002);
  }
  EXPECT_EQ(m.robot_mode(), ArmRobotMode::kIdle);
  m.servoj(m.q(), 0.03, 2000);  // brakes on: ignored
  m.brake_release();
  for (int i = 0; i < 200; ++i) {
    m.step(0.002);
  }
  ASSERT_EQ(m.robot_mode(), ArmRobotMode::kRunning);
  // A reachable target at 1 rad/s is tracked...
  auto q = m.q();
  for (int i = 0; i < 500; ++i) {
    q[0] += 0.002;
    m.servoj(q, 0.03, 2000);
    m.step(0.002);
  }
  EXPECT_NEAR(m.qd()[0], 1.0, 0.05);
  EXPECT_EQ(m.safety_mode(), ArmSafetyMode::kNormal);
  for (double v : m.qd()) {
    EXPECT_LE(std::abs(v), 3.1416);
  }
  // ...a jump that needs more than pi rad/s stops the arm.
  q[1] += 0.5;
  m.servoj(q, 0.03, 2000);
  m.step(0.002);
  EXPECT_EQ(m.safety_mode(), ArmSafetyMode::kProtectiveStop);
  EXPECT_EQ(m.protective_stops(), 1U);
  for (int i = 0; i < 500; ++i) {
    m.step(0.002);
  }
  for (double v : m.qd()) {
    EXPECT_EQ(v, 0.0);
  }
  EXPECT_TRUE(m.unlock_protective_stop());
  EXPECT_TRUE(m.can_move());
}

// A plant whose joints a collision has kicked (a physics engine reports the impulse's velocity,
// far beyond any joint's limit): records what the controller commands after it.
class KickedPlant final : public labmm::drivers::sim::ArmPlant {
 public:
  void step(const Joints& qd_cmd, double dt_s, Joints& q, Joints& qd) override {
    last_cmd = qd_cmd;
    for (std::size_t i = 0; i < 6; ++i) {
      q[i] += qd_cmd[i] * dt_s;
      qd[i] = qd_cmd[i];
    }
    if (kick_next) {
      qd[2] = 26.0;  // seen in bench_sim after the arm struck the table
      kick_next = false;
    }
  }
  Joints last_cmd{};
  bool kick_next = false;
};

TEST(JointModel, NeverCommandsMoreThanTheSpeedLimitAfterACollisionKick) {
  KickedPlant plant;
  JointModel m(ArmModel::kUr5e, &plant);
  m.power_on();
  for (int i = 0; i < 200; ++i) m.step(0.002);
  m.brake_release();
  for (int i = 0; i < 200; ++i) m.step(0.002);
  ASSERT_EQ(m.robot_mode(), ArmRobotMode::kRunning);
  auto q = m.q();
  plant.kick_next = true;
  for (int i = 0; i < 300; ++i) {
    q[0] += 0.001;
    m.servoj(q, 0.03, 2000);
    m.step(0.002);
    for (std::size_t j = 0; j < 6; ++j) {
      ASSERT_LE(std::abs(plant.last_cmd[j]), m.limits().qd_max_rad_s[j] + 1e-12)
          << "cycle " << i << " joint " << j;
    }
  }
  // The kick read as over-speed: a protective stop, and the arm brought to rest.
  EXPECT_EQ(m.safety_mode(), ArmSafetyMode::kProtectiveStop);
  for (double v : m.qd()) EXPECT_EQ(v, 0.0);
}

TEST(MemoryChannel, RefusesBeforeListenCarriesBytesAndReportsClose) {
  labmm::core::runtime::MemoryChannel ch(16);
  EXPECT_EQ(ch.client().open_step(), OpenStatus::kRefused);
  EXPECT_EQ(ch.server().open_step(), OpenStatus::kInProgress);
  EXPECT_EQ(ch.client().open_step(), OpenStatus::kConnected);
  EXPECT_EQ(ch.server().open_step(), OpenStatus::kConnected);
  std::array<std::byte, 20> data{};
  data[0] = std::byte{42};
  const auto w = ch.client().write_some(data);
  EXPECT_EQ(w.bytes, 16U);  // capacity bounds a write: a short write, as on TCP
  std::array<std::byte, 8> in{};
  auto r = ch.server().read_some(in);
  EXPECT_EQ(r.bytes, 8U);
  EXPECT_EQ(in[0], std::byte{42});
  ch.client().close();
  r = ch.server().read_some(in);
  EXPECT_EQ(r.bytes, 8U);  // what was written is still read
  r = ch.server().read_some(in);
  EXPECT_EQ(r.status, IoStatus::kClosed);
}

TEST(Dashboard, AnswersWhatClientsMatch) {
  MemoryLink link;
  UrEmulator emu({}, link.emulator_streams());
  EXPECT_EQ(emu.on_dashboard("robotmode"), "Robotmode: POWER_OFF");
  EXPECT_EQ(emu.on_dashboard("power on"), "Powering on");
  EXPECT_EQ(emu.on_dashboard("brake release"), "Brake releasing");
  emu.step(0);
  emu.step(1'000'000'000);
  EXPECT_EQ(emu.on_dashboard("robotmode"), "Robotmode: RUNNING");
  EXPECT_EQ(emu.on_dashboard("safetystatus"), "Safetystatus: NORMAL");
  EXPECT_EQ(emu.on_dashboard("load prog.urp"), "Loading program: prog.urp");
  EXPECT_EQ(emu.on_dashboard("programState"), "STOPPED prog.urp");
  EXPECT_EQ(emu.on_dashboard("play"), "Starting program");
  EXPECT_EQ(emu.on_dashboard("running"), "Program running: true");
  EXPECT_EQ(emu.on_dashboard("stop"), "Stopped");
  EXPECT_EQ(emu.on_dashboard("PolyscopeVersion").substr(0, 12), "URSoftware 5");
  EXPECT_EQ(emu.on_dashboard("get serial number").substr(0, 2), "20");
  EXPECT_EQ(emu.on_dashboard("unlock protective stop"), "Protective stop releasing");
}

TEST(Dashboard, GreetingAndQuitOverTheStream) {
  MemoryLink link;
  UrEmulator emu({}, link.emulator_streams());
  emu.step(0);
  ASSERT_EQ(link.dashboard.client().open_step(), OpenStatus::kConnected);
  const std::string cmd = "robotmode\nquit\n";
  link.dashboard.client().write_some({reinterpret_cast<const std::byte*>(cmd.data()), cmd.size()});
  emu.step(2'000'000);
  std::array<std::byte, 256> in{};
  const auto r = link.dashboard.client().read_some(in);
  const std::string got(reinterpret_cast<const char*>(in.data()), r.bytes);
  EXPECT_EQ(got,
            "Connected: Universal Robots Dashboard Server\nRobotmode: POWER_OFF\nDisconnected\n");
}

}  // namespace
