// The wheels task and the CAN receive task on the runtime's virtual executive, with the
// simulated drives stepped by the world clock: commands in through the topic, state and
// odometry out (LET), and the hold-safe overrun policy zeroing the set-points.
#include <gtest/gtest.h>

#include <array>

#include "labmm/core/runtime/task_table.hpp"
#include "labmm/core/runtime/virtual_clock.hpp"
#include "labmm/core/runtime/virtual_executive.hpp"
#include "labmm/drivers/linux/socketpair_can_port.hpp"
#include "labmm/drivers/sim/puma/sim_puma_bus.hpp"
#include "tasks/base_task.hpp"
#include "tasks/can_receive_task.hpp"

namespace {

namespace rt = labmm::core::runtime;
namespace cw = labmm::drivers::can_wheels;
using labmm::firmware::BaseCommandTopic;
using labmm::firmware::BaseOdometryTopic;
using labmm::firmware::BaseSafetyTopic;
using labmm::firmware::BaseStateTopic;

struct TaskRig {
  labmm::drivers::linux::SocketpairCanPort host, drives;
  bool connected = labmm::drivers::linux::SocketpairCanPort::connect(host, drives);
  cw::BaseConfig config;
  labmm::drivers::sim::puma::SimPumaBus bus{drives, config};
  cw::BaseController controller{host, config};
  BaseCommandTopic base_command{"base_command"};
  BaseSafetyTopic base_safety{"base_safety"};
  BaseStateTopic base_state{"base_state"};
  BaseOdometryTopic base_odometry{"base_odometry"};
  rt::LatestWriter<rt::BaseCommandMsg> command_writer{base_command, "test"};
  labmm::firmware::CanReceiveTask can_receive{controller};
  labmm::firmware::BaseTask wheels{controller, base_command, base_safety, base_state,
                                   base_odometry};
  std::array<rt::TaskSpec, 2> specs{{
      {0, "can_receive", 4000, 300, 20, 0, rt::OverrunPolicy::kCount},
      {1, "wheels", 20000, 800, 10, 0, rt::OverrunPolicy::kHoldSafe},
  }};
  rt::TaskTable table{specs, 2000, 1};
  rt::VirtualClock world{0};
  rt::VirtualExecutive exec{table, world};

  TaskRig() {
    world.set_step_hook([this](std::int64_t, std::int64_t to) { bus.step(to); });
    std::array<rt::CyclicTask*, 2> tasks{&can_receive, &wheels};
    exec.bind_tasks(tasks);
    exec.init_tasks();
  }
  void command(double vx, int frames) {
    for (int i = 0; i < frames; i += 10) {
      command_writer.publish_now({world.now_ns(), vx, 0.0, 0.0});
      exec.run_frames(10);
    }
  }
  rt::BaseStateMsg state() {
    rt::BaseStateMsg s;
    base_state.read(s);
    return s;
  }
};

TEST(BaseTask, RunsTheBaseOnTheExecutive) {
  TaskRig rig;
  ASSERT_TRUE(rig.connected);
  rig.command(0.0, 200);  // 0.4 s: configured
  EXPECT_EQ(rig.state().mode, rt::BaseMode::kRunning);
  EXPECT_EQ(rig.state().configurations, 1u);
  rig.command(0.5, 1000);  // 2 s at 0.5 m/s
  const double w = 0.5 / rig.config.geometry.wheel_radius_m;
  EXPECT_NEAR(rig.bus.wheel_speeds_radps()[0], w, 0.02 * w);
  rt::BaseOdometryMsg odom;
  ASSERT_GT(rig.base_odometry.read(odom).generation, 0u);
  EXPECT_GT(odom.x_m, 0.7);
  EXPECT_NEAR(odom.vx_mps, 0.5, 0.02);
  // Commands stop: the host watchdog brings the base to rest.
  rig.exec.run_frames(500);
  EXPECT_NEAR(rig.bus.wheel_speeds_radps()[0], 0.0, 0.01);
  EXPECT_NE(rig.state().faults & rt::kBaseFaultCommandTimeout, 0u);
}

TEST(BaseTask, HoldSafeZeroesSetpoints) {
  TaskRig rig;
  rig.command(0.0, 200);
  rig.command(0.4, 500);
  ASSERT_GT(rig.state().setpoint_radps[0], 1.0);
  rt::Tick tick;
  tick.release_ns = rig.world.now_ns();
  rig.wheels.hold_safe(tick);
  EXPECT_EQ(rig.controller.state().setpoint_radps[0], 0.0);
  rig.exec.run_frames(10);  // the next release ramps up again from rest
  EXPECT_LE(rig.controller.state().setpoint_radps[0],
            rig.config.max_wheel_accel_radps2 * 0.02 + 1e-9);
}

}  // namespace
