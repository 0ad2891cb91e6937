// Long scenarios of the base controller against the simulated drives, in virtual time:
// seeded random command streams with random faults (power cycles, bus-off, silent drives, link
// flaps, e-stops, command gaps). Invariants are checked every period; after the faults end the
// base must be running again. Cases from --cases (CI runs a few, a soak many).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

#include "../../unit/can_wheels/base_rig.hpp"
#include "labmm/test/test_options.hpp"

namespace {

using labmm::core::runtime::BaseMode;
using labmm::test::BaseRig;

struct Rng {
  std::uint64_t s;
  std::uint64_t next() {
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform(double lo, double hi) {
    return lo + (hi - lo) * static_cast<double>(next() >> 11) * 0x1.0p-53;
  }
  int below(int n) { return static_cast<int>(next() % static_cast<std::uint64_t>(n)); }
};

// Checks the per-period invariants; returns false (with a gtest failure) on the first breach.
struct Invariants {
  labmm::core::robot::WheelSpeeds prev{};
  bool check(const BaseRig& rig, bool command_fresh, int period) {
    const auto& st = rig.controller.state();
    const double max_step = rig.config.max_wheel_accel_radps2 * 1e-9 *
                            static_cast<double>(rig.config.control_period_ns);
    for (std::size_t i = 0; i < 4; ++i) {
      const double sp = st.setpoint_radps[i];
      EXPECT_TRUE(std::isfinite(sp));
      if (std::fabs(sp) > rig.config.max_wheel_radps + 1e-9) {
        ADD_FAILURE() << "period " << period << ": set-point above the limit";
        return false;
      }
      if (st.mode != BaseMode::kRunning && sp != 0.0) {
        ADD_FAILURE() << "period " << period << ": set-point while not running";
        return false;
      }
      if (st.mode == BaseMode::kRunning && std::fabs(sp - prev[i]) > max_step + 1e-9) {
        ADD_FAILURE() << "period " << period << ": acceleration limit broken";
        return false;
      }
      if (st.mode == BaseMode::kRunning && !command_fresh &&
          std::fabs(sp) > std::fabs(prev[i]) + 1e-12) {
        ADD_FAILURE() << "period " << period << ": speeding up without a fresh command";
        return false;
      }
    }
    prev = st.setpoint_radps;
    return true;
  }
};

// FNV-1a over the values a period publishes (fields, not struct bytes: no padding).
struct TraceHash {
  std::uint64_t h = 1469598103934665603ull;
  void add(const void* p, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ull;
  }
  void add(const BaseRig& rig) {
    const auto& st = rig.controller.state();
    const auto& od = rig.controller.odometry();
    add(&st.mode, sizeof(st.mode));
    add(&st.faults, sizeof(st.faults));
    add(st.setpoint_radps.data(), sizeof(st.setpoint_radps));
    add(st.wheel_speed_radps.data(), sizeof(st.wheel_speed_radps));
    add(st.wheel_position_rad.data(), sizeof(st.wheel_position_rad));
    add(&od.x_m, sizeof(od.x_m));
    add(&od.y_m, sizeof(od.y_m));
    add(&od.yaw_rad, sizeof(od.yaw_rad));
  }
};

// One random scenario; trace (if given) accumulates every period's published values.
void run_random_scenario(std::uint64_t seed, std::uint64_t c, TraceHash* trace) {
  {
    Rng rng{seed * 1000003u + c};
    BaseRig rig;
    Invariants inv;
    int period = 0;
    std::int64_t last_command_ns = -1'000'000'000'000;
    int silent_until[4] = {-1, -1, -1, -1};
    int link_up_at = -1;
    bool estop = false;
    int estop_release_at = -1;
    double vx = 0, vy = 0, w = 0;
    bool publishing = true;
    const int total = 1500;  // 30 s
    for (; period < total; ++period) {
      if (period % 50 == 0) {
        vx = rng.uniform(-1.2, 1.2);
        vy = rng.uniform(-1.2, 1.2);
        w = rng.uniform(-1.5, 1.5);
        publishing = rng.below(5) != 0;  // sometimes a gap: the host watchdog's case
      }
      if (period > 100 && period < total - 300 && rng.below(60) == 0) {
        switch (rng.below(5)) {
          case 0:
            rig.bus.power_cycle(static_cast<std::size_t>(rng.below(4)));
            break;
          case 1:
            rig.bus.inject_bus_off(rig.now_ns, 20'000'000 * (1 + rng.below(20)));
            break;
          case 2: {
            const int wheel = rng.below(4);
            rig.bus.set_silent(static_cast<std::size_t>(wheel), true);
            silent_until[wheel] = period + 5 + rng.below(40);
            break;
          }
          case 3:
            rig.host_port.set_link_up(false);
            link_up_at = period + 1 + rng.below(30);
            break;
          default:
            rig.press_estop(true);
            estop = true;
            estop_release_at = period + 1 + rng.below(30);
            break;
        }
      }
      for (std::size_t i = 0; i < 4; ++i) {
        if (period == silent_until[i]) rig.bus.set_silent(i, false);
      }
      if (period == link_up_at) rig.host_port.set_link_up(true);
      if (estop && period == estop_release_at) {
        rig.press_estop(false);
        rig.request_enable();
        estop = false;
      }
      if (publishing) {
        rig.controller.set_command({rig.now_ns, vx, vy, w});
        last_command_ns = rig.now_ns;
      }
      const bool fresh = rig.now_ns - last_command_ns <=
                         rig.config.watchdog_periods * rig.config.control_period_ns;
      rig.cycle();
      if (trace != nullptr) trace->add(rig);
      ASSERT_TRUE(inv.check(rig, fresh, period)) << "case " << c;
    }
    // Faults ended 300 periods ago at the latest: running again, and following commands.
    ASSERT_EQ(rig.controller.state().mode, BaseMode::kRunning) << "case " << c;
    rig.drive(0.3, 0.0, 0.0, 60);
    const double expect = 0.3 / rig.config.geometry.wheel_radius_m;
    for (std::size_t i = 0; i < 4; ++i) {
      EXPECT_NEAR(rig.bus.wheel_speeds_radps()[i], expect, 0.05 * expect) << "case " << c;
    }
  }
}

TEST(BaseSimScenario, RandomFaultsKeepInvariantsAndRecover) {
  const std::uint64_t cases = labmm::test::case_count(6);
  for (std::uint64_t c = 0; c < cases; ++c) {
    run_random_scenario(labmm::test::seed(), c, nullptr);
    if (HasFatalFailure()) return;
  }
}

// Virtual time over a real socketpair is still deterministic: the same seed gives the same
// trace of published values, a different seed another.
TEST(BaseSimScenario, SameSeedSameTrace) {
  TraceHash a, b, other;
  run_random_scenario(labmm::test::seed(), 0, &a);
  run_random_scenario(labmm::test::seed(), 0, &b);
  run_random_scenario(labmm::test::seed() + 1, 0, &other);
  EXPECT_EQ(a.h, b.h);
  EXPECT_NE(a.h, other.h);
}

TEST(BaseSimScenario, SquarePathOdometryMatchesTheWheels) {
  BaseRig rig;
  ASSERT_TRUE(rig.run_until(BaseMode::kRunning, 40));
  // Side by side with the controller, integrate the simulated wheels' true angle increments.
  double x = 0, y = 0, yaw = 0;
  auto last = rig.bus.wheel_positions_rad();
  auto integrate = [&] {
    const auto now = rig.bus.wheel_positions_rad();
    labmm::core::robot::WheelSpeeds d{};
    for (std::size_t i = 0; i < 4; ++i) d[i] = now[i] - last[i];
    last = now;
    const auto t = rig.controller.kinematics().twist(d);
    const double mid = yaw + 0.5 * t.omega_radps;
    x += t.vx_mps * std::cos(mid) - t.vy_mps * std::sin(mid);
    y += t.vx_mps * std::sin(mid) + t.vy_mps * std::cos(mid);
    yaw += t.omega_radps;
  };
  for (int side = 0; side < 4; ++side) {
    for (int i = 0; i < 100; ++i) {
      rig.drive(0.5, 0.0, 0.0, 1);
      integrate();
    }
    for (int i = 0; i < 79; ++i) {  // about a quarter turn at 1 rad/s incl. ramps
      rig.drive(0.0, 0.0, 1.0, 1);
      integrate();
    }
  }
  rig.run(20);
  integrate();
  const auto& o = rig.controller.odometry();
  // The controller sees positions quantised to 1/1024 motor rev and one period late; over the
  // whole path they agree to millimetres.
  EXPECT_NEAR(o.x_m, x, 0.01);
  EXPECT_NEAR(o.y_m, y, 0.01);
  EXPECT_NEAR(std::remainder(o.yaw_rad - yaw, 2 * 3.141592653589793), 0.0, 0.01);
  const double travelled = std::hypot(x, y);
  EXPECT_LT(travelled, 1.5);  // a (rough) square closes on itself
}

}  // namespace
