// The base controller against simulated Puma drives over the socketpair bus, in virtual time:
// start-up configuration with read-back, motion and odometry, saturation and acceleration
// limits, the host watchdog, stale feedback, a power cycle, bus-off, link-down, the e-stop
// latch, and no allocation in the cyclic path.
#include "labmm/drivers/can_wheels/base_controller.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>

#include "base_rig.hpp"
#include "labmm/drivers/can_wheels/fixed_point.hpp"
#include "labmm/test/counting_allocator.hpp"

namespace {

namespace cw = labmm::drivers::can_wheels;
using labmm::core::runtime::BaseMode;
using labmm::core::runtime::CanFrame;
using labmm::core::runtime::CanStatus;
using labmm::test::BaseRig;
namespace rt = labmm::core::runtime;

constexpr int kStartupPeriods = 30;

void expect_configured(const BaseRig& rig) {
  const auto items = cw::config_items(rig.config);
  for (std::size_t w = 0; w < 4; ++w) {
    const auto& d = rig.bus.drive(w);
    EXPECT_EQ(d.encoder_lines(), 1024) << "wheel " << w;
    EXPECT_EQ(d.control_mode(), cw::kModeSpeed) << "wheel " << w;
    EXPECT_TRUE(d.enabled()) << "wheel " << w;
    EXPECT_FALSE(d.power_flag()) << "wheel " << w;
  }
  EXPECT_EQ(items[1].bytes[0], 0x00);  // 1024 = 0x0400 little-endian
  EXPECT_EQ(items[1].bytes[1], 0x04);
}

TEST(BaseConfig, DefaultsAreValidAndBadKeysAreNamed) {
  cw::BaseConfig c;
  EXPECT_EQ(cw::invalid_key(c), nullptr);
  c.device[2] = 5;  // duplicate of FR
  EXPECT_STREQ(cw::invalid_key(c), "device");
  c = {};
  c.device[0] = 0;  // broadcast
  EXPECT_STREQ(cw::invalid_key(c), "device");
  c = {};
  c.direction[1] = 0;
  EXPECT_STREQ(cw::invalid_key(c), "direction");
  c = {};
  c.geometry.wheel_radius_m = -1.0;
  EXPECT_STREQ(cw::invalid_key(c), "wheel_radius_m");
  c = {};
  c.max_wheel_radps = 50.0;  // 37 700 motor RPM at 79:1: beyond 16.16 (32 767)
  EXPECT_STREQ(cw::invalid_key(c), "max_wheel_radps");
  c = {};
  c.watchdog_periods = 0;
  EXPECT_STREQ(cw::invalid_key(c), "watchdog_periods");
}

TEST(BaseController, StartsByConfiguringAndVerifying) {
  BaseRig rig;
  EXPECT_EQ(rig.controller.state().mode, BaseMode::kIdle);
  rig.cycle();
  EXPECT_EQ(rig.controller.state().mode, BaseMode::kConfiguring);
  // Drives power up reporting the power-cycled flag, in voltage mode, unconfigured.
  EXPECT_TRUE(rig.bus.drive(0).power_flag());
  ASSERT_TRUE(rig.run_until(BaseMode::kRunning, kStartupPeriods));
  EXPECT_EQ(rig.controller.state().configurations, 1u);
  EXPECT_EQ(rig.controller.state().verify_failures, 0u);
  expect_configured(rig);
  EXPECT_EQ(rig.controller.state().faults & ~rt::kBaseFaultCommandTimeout, 0u);
}

// Alters the payload of the first encoder-lines write to one drive, as a corrupted frame or a
// drive that refuses the value would: the read-back must catch it and the write be repeated.
class TamperingPort final : public rt::CanPort {
 public:
  explicit TamperingPort(rt::CanPort& inner) : inner_(inner) {}
  CanStatus try_send(const CanFrame& f) override {
    CanFrame out = f;
    if ((!tampered_ || persistent_) && f.len == 2 &&
        f.id == cw::puma_id(cw::ApiClass::kConfiguration, cw::config_api::kEncoderLines, 5)) {
      out.data[0] = 0xFF;
      tampered_ = true;
    }
    return inner_.try_send(out);
  }
  CanStatus try_receive(CanFrame& f) override { return inner_.try_receive(f); }
  bool tampered_ = false;
  bool persistent_ = false;

 private:
  rt::CanPort& inner_;
};

TEST(BaseController, ReadBackMismatchIsRewritten) {
  // The rig owns the bus and drives; a second controller talks through the tampering port
  // (the rig's own controller is never stepped, so it stays silent).
  BaseRig base;
  TamperingPort tamper(base.host_port);
  cw::BaseController controller(tamper, base.config);
  controller.start(base.now_ns);
  for (int i = 0; i < kStartupPeriods && controller.state().mode != BaseMode::kRunning; ++i) {
    controller.step(base.now_ns);
    base.bus.step(base.now_ns + 1'000'000);
    base.now_ns += base.period();
    base.bus.step(base.now_ns);
  }
  EXPECT_TRUE(tamper.tampered_);
  ASSERT_EQ(controller.state().mode, BaseMode::kRunning);
  EXPECT_GE(controller.state().verify_failures, 1u);
  EXPECT_EQ(base.bus.drive(1).encoder_lines(), 1024);
}

TEST(BaseController, SilentDriveAtStartUpWaitsForItThenConfigures) {
  BaseRig rig;
  rig.bus.set_silent(2, true);
  ASSERT_TRUE(rig.run_until(BaseMode::kStaleFeedback, 200));
  EXPECT_EQ(rig.controller.state().verify_failures, 3u);  // config_attempts timed out
  EXPECT_NE(rig.controller.state().faults & rt::kBaseFaultStaleFeedback, 0u);
  rig.run(20);
  EXPECT_EQ(rig.controller.state().mode, BaseMode::kStaleFeedback);  // waits, sends no speed
  for (double s : rig.controller.state().setpoint_radps) EXPECT_EQ(s, 0.0);
  rig.bus.set_silent(2, false);  // the drive is back: configured without anyone's help
  ASSERT_TRUE(rig.run_until(BaseMode::kRunning, kStartupPeriods));
  expect_configured(rig);
}

TEST(BaseController, RefusedConfigurationNeedsReEnable) {
  BaseRig base;
  TamperingPort tamper(base.host_port);
  tamper.persistent_ = true;  // every encoder-lines write to drive 5 arrives corrupted
  cw::BaseController controller(tamper, base.config);
  controller.start(base.now_ns);
  auto cycle = [&] {
    controller.step(base.now_ns);
    base.bus.step(base.now_ns + 1'000'000);
    base.now_ns += base.period();
    base.bus.step(base.now_ns);
  };
  for (int i = 0; i < 200 && controller.state().mode != BaseMode::kFault; ++i) cycle();
  ASSERT_EQ(controller.state().mode, BaseMode::kFault);
  EXPECT_NE(controller.state().faults & rt::kBaseFaultConfigFailed, 0u);
  EXPECT_EQ(controller.state().verify_failures, 3u);
  for (int i = 0; i < 20; ++i) cycle();
  EXPECT_EQ(controller.state().mode, BaseMode::kFault);  // stays until re-enabled
  EXPECT_FALSE(base.bus.drive(1).enabled());
  tamper.persistent_ = false;
  rt::BaseSafetyMsg safety{};
  safety.enable_requests = 1;
  controller.set_safety(safety);
  for (int i = 0; i < kStartupPeriods && controller.state().mode != BaseMode::kRunning; ++i) {
    cycle();
  }
  ASSERT_EQ(controller.state().mode, BaseMode::kRunning);
  EXPECT_EQ(base.bus.drive(1).encoder_lines(), 1024);
}

TEST(BaseController, DrivesForwardWithSignsAndOdometry) {
  BaseRig rig;
  ASSERT_TRUE(rig.run_until(BaseMode::kRunning, kStartupPeriods));
  rig.drive(0.5, 0.0, 0.0, 100);  // 2 s
  const double w = 0.5 / rig.config.geometry.wheel_radius_m;
  const auto sim = rig.bus.wheel_speeds_radps();
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_NEAR(sim[i], w, 0.01 * w) << i;
    EXPECT_NEAR(rig.controller.state().wheel_speed_radps[i], w, 0.01 * w) << i;
  }
  // Mirrored right-hand drives turn backwards for forward motion.
  EXPECT_GT(rig.bus.drive(0).motor_rpm(), 0.0);
  EXPECT_LT(rig.bus.drive(1).motor_rpm(), 0.0);
  EXPECT_GT(rig.bus.drive(2).motor_rpm(), 0.0);
  EXPECT_LT(rig.bus.drive(3).motor_rpm(), 0.0);
  const auto& odom = rig.controller.odometry();
  // 2 s at 0.5 m/s minus the acceleration ramp (~0.35 s at 20 rad/s^2) and the drive's lag.
  EXPECT_GT(odom.x_m, 0.8);
  EXPECT_LT(odom.x_m, 1.0);
  EXPECT_NEAR(odom.y_m, 0.0, 1e-3);
  EXPECT_NEAR(odom.yaw_rad, 0.0, 1e-3);
  EXPECT_NEAR(odom.vx_mps, 0.5, 0.01);
  // Odometry agrees with the simulated wheels' true travel through the same kinematics.
  const auto truth = rig.controller.kinematics().twist(rig.bus.wheel_positions_rad());
  EXPECT_NEAR(odom.x_m, truth.vx_mps, 0.02);
}

TEST(BaseController, StrafeAndTurnOdometry) {
  BaseRig rig;
  ASSERT_TRUE(rig.run_until(BaseMode::kRunning, kStartupPeriods));
  rig.drive(0.0, 0.3, 0.0, 100);
  EXPECT_NEAR(rig.controller.odometry().x_m, 0.0, 1e-3);
  EXPECT_GT(rig.controller.odometry().y_m, 0.45);
  rig.drive(0.0, 0.0, 0.5, 150);
  EXPECT_GT(rig.controller.odometry().yaw_rad, 1.2);
  EXPECT_NEAR(rig.controller.odometry().omega_radps, 0.5, 0.02);
}

TEST(BaseController, SaturationKeepsDirectionAndAccelerationIsLimited) {
  BaseRig rig;
  ASSERT_TRUE(rig.run_until(BaseMode::kRunning, kStartupPeriods));
  const double max_step = rig.config.max_wheel_accel_radps2 * 0.02;
  auto prev = rig.controller.state().setpoint_radps;
  for (int i = 0; i < 100; ++i) {
    rig.drive(3.0, 1.0, 0.0, 1);  // far beyond 14.5 rad/s per wheel
    const auto sp = rig.controller.state().setpoint_radps;
    double peak_change = 0.0;
    for (std::size_t k = 0; k < 4; ++k)
      peak_change = std::fmax(peak_change, std::fabs(sp[k] - prev[k]));
    ASSERT_LE(peak_change, max_step + 1e-9) << "period " << i;
    prev = sp;
  }
  const auto sp = rig.controller.state().setpoint_radps;
  double peak = 0.0;
  for (double s : sp) peak = std::fmax(peak, std::fabs(s));
  EXPECT_NEAR(peak, rig.config.max_wheel_radps, 1e-9);
  EXPECT_LT(rig.controller.state().saturation_scale, 1.0);
  const auto t = rig.controller.kinematics().twist(sp);
  EXPECT_NEAR(t.vx_mps / t.vy_mps, 3.0, 1e-9);  // direction kept
  EXPECT_NEAR(t.omega_radps, 0.0, 1e-9);
}

TEST(BaseController, HostWatchdogStopsAfterThreePeriods) {
  BaseRig rig;
  ASSERT_TRUE(rig.run_until(BaseMode::kRunning, kStartupPeriods));
  rig.drive(0.3, 0.0, 0.0, 50);
  const double w = 0.3 / rig.config.geometry.wheel_radius_m;
  EXPECT_NEAR(rig.controller.state().setpoint_radps[0], w, 1e-9);
  const std::uint32_t stops = rig.controller.state().watchdog_stops;
  // The last command was stamped one period ago; it is still fresh for three periods.
  rig.run(2);
  EXPECT_NEAR(rig.controller.state().setpoint_radps[0], w, 1e-9);
  EXPECT_EQ(rig.controller.state().faults & rt::kBaseFaultCommandTimeout, 0u);
  rig.run(1);  // age 3 periods: not older than three
  EXPECT_NEAR(rig.controller.state().setpoint_radps[0], w, 1e-9);
  rig.run(1);  // age 4 periods: stop
  EXPECT_LT(rig.controller.state().setpoint_radps[0], w);
  EXPECT_NE(rig.controller.state().faults & rt::kBaseFaultCommandTimeout, 0u);
  EXPECT_EQ(rig.controller.state().watchdog_stops, stops + 1);
  rig.run(30);
  for (double s : rig.controller.state().setpoint_radps) EXPECT_EQ(s, 0.0);
  EXPECT_NEAR(rig.bus.wheel_speeds_radps()[0], 0.0, 0.01);
  // A fresh command resumes motion.
  rig.drive(0.3, 0.0, 0.0, 40);
  EXPECT_NEAR(rig.controller.state().setpoint_radps[0], w, 1e-9);
  EXPECT_EQ(rig.controller.state().faults & rt::kBaseFaultCommandTimeout, 0u);
}

TEST(BaseController, StaleFeedbackStopsThenReconfigures) {
  BaseRig rig;
  ASSERT_TRUE(rig.run_until(BaseMode::kRunning, kStartupPeriods));
  rig.drive(0.3, 0.0, 0.0, 30);
  rig.bus.set_silent(3, true);
  int periods = 0;
  while (rig.controller.state().mode == BaseMode::kRunning && periods < 20) {
    rig.drive(0.3, 0.0, 0.0, 1);
    ++periods;
  }
  ASSERT_EQ(rig.controller.state().mode, BaseMode::kStaleFeedback);
  // Stale after feedback_stale_ns (100 ms = 5 periods), detected within one more period.
  EXPECT_GE(periods, 5);
  EXPECT_LE(periods, 7);
  EXPECT_NE(rig.controller.state().faults & rt::kBaseFaultStaleFeedback, 0u);
  rig.drive(0.3, 0.0, 0.0, 20);
  for (double s : rig.controller.state().setpoint_radps) EXPECT_EQ(s, 0.0);
  EXPECT_NEAR(rig.bus.wheel_speeds_radps()[0], 0.0, 0.01);  // the healthy drives stopped
  rig.bus.set_silent(3, false);
  rig.drive(0.3, 0.0, 0.0, 1);
  rig.drive(0.3, 0.0, 0.0, 1);
  EXPECT_EQ(rig.controller.state().mode, BaseMode::kConfiguring);
  for (int i = 0; i < kStartupPeriods && rig.controller.state().mode != BaseMode::kRunning; ++i) {
    rig.drive(0.3, 0.0, 0.0, 1);
  }
  ASSERT_EQ(rig.controller.state().mode, BaseMode::kRunning);
  EXPECT_EQ(rig.controller.state().configurations, 2u);
  EXPECT_EQ(rig.controller.state().stale_faults, 1u);
}

TEST(BaseController, PowerCycleReconfiguresBeforeReEnabling) {
  BaseRig rig;
  ASSERT_TRUE(rig.run_until(BaseMode::kRunning, kStartupPeriods));
  rig.drive(0.3, 0.0, 0.0, 30);
  rig.bus.power_cycle(1);
  EXPECT_EQ(rig.bus.drive(1).encoder_lines(), 0);
  int periods = 0;
  while (rig.controller.state().mode == BaseMode::kRunning && periods < 10) {
    rig.drive(0.3, 0.0, 0.0, 1);
    ++periods;
  }
  ASSERT_EQ(rig.controller.state().mode, BaseMode::kConfiguring);
  EXPECT_LE(periods, 5);  // the power flag is polled round-robin: one drive per period
  EXPECT_EQ(rig.controller.state().power_cycles, 1u);
  for (double s : rig.controller.state().setpoint_radps) EXPECT_EQ(s, 0.0);
  for (int i = 0; i < kStartupPeriods && rig.controller.state().mode != BaseMode::kRunning; ++i) {
    rig.drive(0.3, 0.0, 0.0, 1);
  }
  ASSERT_EQ(rig.controller.state().mode, BaseMode::kRunning);
  expect_configured(rig);
  rig.drive(0.3, 0.0, 0.0, 50);
  EXPECT_NEAR(rig.bus.wheel_speeds_radps()[1], 0.3 / rig.config.geometry.wheel_radius_m, 0.05);
  EXPECT_EQ(rig.controller.state().power_cycles, 1u);
}

TEST(BaseController, BusOffStopsWaitsForRestartAndReconfigures) {
  BaseRig rig;
  ASSERT_TRUE(rig.run_until(BaseMode::kRunning, kStartupPeriods));
  rig.drive(0.3, 0.0, 0.0, 30);
  rig.bus.inject_bus_off(rig.now_ns, 200'000'000);
  rig.drive(0.3, 0.0, 0.0, 1);
  ASSERT_EQ(rig.controller.state().mode, BaseMode::kBusOff);
  EXPECT_EQ(rig.controller.state().bus_offs, 1u);
  const auto frames_before = rig.host_port.stats().sent;
  rig.drive(0.3, 0.0, 0.0, 2);  // within bus_off_min_wait: nothing is sent
  EXPECT_EQ(rig.host_port.stats().sent, frames_before);
  rig.drive(0.3, 0.0, 0.0, 12);
  EXPECT_NE(rig.controller.state().mode, BaseMode::kRunning);
  for (int i = 0; i < 60 && rig.controller.state().mode != BaseMode::kRunning; ++i) {
    rig.drive(0.3, 0.0, 0.0, 1);
  }
  ASSERT_EQ(rig.controller.state().mode, BaseMode::kRunning);
  EXPECT_EQ(rig.controller.state().configurations, 2u);
  EXPECT_GT(rig.bus.stats().frames_lost, 0u);
}

TEST(BaseController, BusOffWithoutRestartFrameRecoversOnAnswer) {
  BaseRig rig;
  ASSERT_TRUE(rig.run_until(BaseMode::kRunning, kStartupPeriods));
  CanFrame busoff;
  busoff.error = true;
  busoff.id = cw::kCanErrorBusOff;
  busoff.len = 8;
  ASSERT_EQ(rig.drive_port.try_send(busoff), CanStatus::kOk);
  rig.run(1);
  ASSERT_EQ(rig.controller.state().mode, BaseMode::kBusOff);
  ASSERT_TRUE(rig.run_until(BaseMode::kConfiguring, 10));
  ASSERT_TRUE(rig.run_until(BaseMode::kRunning, kStartupPeriods));
}

TEST(BaseController, LinkDownWaitsAndReopens) {
  BaseRig rig;
  ASSERT_TRUE(rig.run_until(BaseMode::kRunning, kStartupPeriods));
  rig.drive(0.3, 0.0, 0.0, 20);
  rig.host_port.set_link_up(false);
  rig.drive(0.3, 0.0, 0.0, 2);
  ASSERT_EQ(rig.controller.state().mode, BaseMode::kLinkDown);
  EXPECT_NE(rig.controller.state().faults & rt::kBaseFaultLinkDown, 0u);
  rig.drive(0.3, 0.0, 0.0, 10);  // the drives' own watchdog stops them meanwhile
  EXPECT_NEAR(rig.bus.wheel_speeds_radps()[0], 0.0, 0.05);
  rig.host_port.set_link_up(true);
  for (int i = 0; i < kStartupPeriods && rig.controller.state().mode != BaseMode::kRunning; ++i) {
    rig.drive(0.3, 0.0, 0.0, 1);
  }
  ASSERT_EQ(rig.controller.state().mode, BaseMode::kRunning);
  EXPECT_EQ(rig.controller.state().link_downs, 1u);
  EXPECT_EQ(rig.controller.state().configurations, 2u);
  EXPECT_EQ(rig.host_port.stats().reopens, 1u);
}

TEST(BaseController, EstopLatchesUntilExplicitReEnable) {
  BaseRig rig;
  ASSERT_TRUE(rig.run_until(BaseMode::kRunning, kStartupPeriods));
  rig.drive(0.3, 0.0, 0.0, 30);
  rig.press_estop(true);
  rig.drive(0.3, 0.0, 0.0, 1);
  ASSERT_EQ(rig.controller.state().mode, BaseMode::kEstop);
  rig.drive(0.3, 0.0, 0.0, 10);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_FALSE(rig.bus.drive(i).enabled());
  EXPECT_NEAR(rig.bus.wheel_speeds_radps()[0], 0.0, 0.01);
  rig.request_enable();  // while pressed: void
  rig.drive(0.3, 0.0, 0.0, 5);
  EXPECT_EQ(rig.controller.state().mode, BaseMode::kEstop);
  rig.press_estop(false);  // released: still latched
  rig.drive(0.3, 0.0, 0.0, 20);
  EXPECT_EQ(rig.controller.state().mode, BaseMode::kEstop);
  EXPECT_NE(rig.controller.state().faults & rt::kBaseFaultEstop, 0u);
  rig.request_enable();
  rig.drive(0.3, 0.0, 0.0, 1);
  EXPECT_EQ(rig.controller.state().mode, BaseMode::kConfiguring);
  for (int i = 0; i < kStartupPeriods && rig.controller.state().mode != BaseMode::kRunning; ++i) {
    rig.drive(0.3, 0.0, 0.0, 1);
  }
  ASSERT_EQ(rig.controller.state().mode, BaseMode::kRunning);
  rig.drive(0.3, 0.0, 0.0, 40);
  EXPECT_NEAR(rig.bus.wheel_speeds_radps()[0], 0.3 / rig.config.geometry.wheel_radius_m, 0.05);
}

TEST(BaseController, CyclicPathDoesNotAllocate) {
  BaseRig rig;
  ASSERT_TRUE(rig.run_until(BaseMode::kRunning, kStartupPeriods));
  rig.drive(0.2, 0.1, 0.1, 5);
  const auto before = labmm::test::allocation_count();
  for (int i = 0; i < 200; ++i) {
    rig.controller.set_command({rig.now_ns, 0.2, 0.1, 0.1});
    rig.controller.drain(rig.now_ns);
    rig.controller.step(rig.now_ns);
    rig.bus.step(rig.now_ns + 1'000'000);
    rig.now_ns += rig.period();
  }
  rig.bus.power_cycle(0);  // reconfiguration is cyclic work too
  for (int i = 0; i < 40; ++i) {
    rig.controller.step(rig.now_ns);
    rig.bus.step(rig.now_ns + 1'000'000);
    rig.now_ns += rig.period();
  }
  EXPECT_EQ(labmm::test::allocation_count(), before);
  EXPECT_EQ(rig.controller.state().power_cycles, 1u);
}

}  // namespace
