// GripperTask at the reference table's 10 Hz on a 2 ms base frame, on the simulated Hand-E through
// the in-process RTU port: commands in through the gripper_command topic, status out through
// gripper_status, with logical execution time (a status is visible from the next release).
#include <gtest/gtest.h>

#include <cstdint>

#include "labmm/core/runtime/latest.hpp"
#include "labmm/core/runtime/latest_reader.hpp"
#include "labmm/core/runtime/latest_writer.hpp"
#include "labmm/drivers/gripper/hande_driver.hpp"
#include "labmm/drivers/sim/hande/hande_rtu_slave.hpp"
#include "labmm/drivers/sim/hande/sim_register_port.hpp"
#include "labmm/drivers/sim/hande/simulated_hande.hpp"
#include "tasks/gripper_task.hpp"

namespace g = labmm::drivers::gripper;
namespace sim = labmm::drivers::sim;
namespace rt = labmm::core::runtime;

namespace {

constexpr std::int64_t kBaseFrameNs = 2'000'000;
constexpr std::uint32_t kPeriodFrames = 50;  // 100 ms

struct TaskRig {
  TaskRig()
      : hande([] {
          sim::SimulatedHandeConfig c;
          c.activation_duration_ns = 300'000'000;
          return c;
        }()),
        slave(hande, 9),
        port(slave),
        driver(port, g::HandeConfig{}),
        command_topic("gripper_command"),
        status_topic("gripper_status"),
        task(driver, command_topic, status_topic),
        mission(command_topic, "mission"),
        status(status_topic) {}

  rt::Tick tick() const {
    rt::Tick t;
    t.frame = run * kPeriodFrames;
    t.release_ns = static_cast<std::int64_t>(t.frame) * kBaseFrameNs;
    t.period_ns = kPeriodFrames * kBaseFrameNs;
    t.period_frames = kPeriodFrames;
    t.run = run;
    return t;
  }
  // Runs n releases; returns the status visible at the release after the last.
  rt::GripperStatusMsg run_releases(int n) {
    for (int i = 0; i < n; ++i, ++run) task.step(tick());
    rt::GripperStatusMsg s;
    status.read(tick(), s);
    return s;
  }
  void send(rt::GripperCommandKind kind, double opening_m = 0.0) {
    rt::GripperCommandMsg c;
    c.kind = kind;
    c.opening_m = opening_m;
    c.speed_mps = 0.15;
    c.force_n = 60.0;
    mission.publish_now(c);
  }

  sim::SimulatedHande hande;
  sim::HandeRtuSlave slave;
  sim::SimRegisterPort port;
  g::HandeDriver driver;
  rt::Latest<rt::GripperCommandMsg> command_topic;
  rt::Latest<rt::GripperStatusMsg> status_topic;
  labmm::firmware::GripperTask task;
  rt::LatestWriter<rt::GripperCommandMsg> mission;
  rt::LatestReader<rt::GripperStatusMsg> status;
  std::uint64_t run = 0;
};

}  // namespace

TEST(GripperTask, ActivatesAndGraspsThroughItsTopics) {
  TaskRig rig;
  rig.hande.set_object_width_m(0.030);
  rig.send(rt::GripperCommandKind::kActivate);
  auto s = rig.run_releases(12);  // 1.2 s: reset, confirm, rACT, 0.3 s activation, polls
  EXPECT_TRUE(s.activated);
  EXPECT_EQ(s.command_result, rt::GripperCommandResult::kDone);
  const std::uint32_t seq = s.command_seq;

  rig.send(rt::GripperCommandKind::kMove, 0.0);
  s = rig.run_releases(8);  // 20 mm at 0.15 m/s: 0.13 s, plus the 10 Hz polls
  EXPECT_EQ(s.command_seq, seq + 1);
  EXPECT_EQ(s.command_result, rt::GripperCommandResult::kDone);
  EXPECT_TRUE(s.holding);
  EXPECT_NEAR(s.opening_m, 0.030, 0.05 / 255);

  // The command topic still holds the move: it is not applied again.
  s = rig.run_releases(10);
  EXPECT_EQ(s.command_seq, seq + 1);
  EXPECT_EQ(rig.task.refused_commands(), 0U);
}

TEST(GripperTask, StatusIsVisibleFromTheNextRelease) {
  TaskRig rig;
  rig.task.step(rig.tick());  // publishes in release 0
  rt::GripperStatusMsg s;
  EXPECT_FALSE(rig.status.read(rig.tick(), s));  // not visible within release 0
  ++rig.run;
  EXPECT_TRUE(rig.status.read(rig.tick(), s));  // visible at release 1
}

TEST(GripperTask, CountsRefusedCommands) {
  TaskRig rig;
  rig.send(rt::GripperCommandKind::kMove, 0.2);  // beyond the 50 mm stroke
  rig.run_releases(2);
  EXPECT_EQ(rig.task.refused_commands(), 1U);
}
