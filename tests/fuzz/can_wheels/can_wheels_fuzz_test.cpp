// Random frames, seeded (--seed) and counted (--cases): the parser never accepts what it should
// not, and a running base controller fed garbage on its bus (random Puma answers, foreign
// frames, error frames) never sends an unbounded or non-finite set-point, and recovers.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

#include "../../unit/can_wheels/base_rig.hpp"
#include "labmm/drivers/can_wheels/puma_codec.hpp"
#include "labmm/test/test_options.hpp"

namespace {

namespace cw = labmm::drivers::can_wheels;
using labmm::core::runtime::BaseMode;
using labmm::core::runtime::CanFrame;
using labmm::test::BaseRig;

struct Rng {
  std::uint64_t s;
  std::uint64_t next() {
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
};

CanFrame random_frame(Rng& rng, bool puma_biased) {
  CanFrame f;
  const std::uint64_t r = rng.next();
  f.extended = (r & 1) != 0 || puma_biased;
  f.remote = (r & 0x70) == 0x70;
  f.error = !puma_biased && (r & 0x3F00) == 0x3F00;
  f.len = static_cast<std::uint8_t>((r >> 16) % 9);
  f.id = static_cast<std::uint32_t>(rng.next()) & (f.extended ? 0x1FFFFFFFu : 0x7FFu);
  if (puma_biased) {
    const auto cls = static_cast<cw::ApiClass>((r >> 24) % 9);
    const std::uint8_t devices[] = {3, 5, 2, 4, 0, 9};
    f.id = cw::puma_id(cls, static_cast<std::uint8_t>((r >> 32) % 16), devices[(r >> 40) % 6]);
  }
  const std::uint64_t d = rng.next();
  for (int i = 0; i < 8; ++i)
    f.data[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(d >> (8 * i));
  return f;
}

TEST(CanWheelsFuzz, ParserAcceptsOnlyPumaDataFrames) {
  Rng rng{labmm::test::seed()};
  const std::uint64_t cases = labmm::test::case_count(300) * 100;
  for (std::uint64_t c = 0; c < cases; ++c) {
    const CanFrame f = random_frame(rng, (c & 1) != 0);
    cw::PumaMessage m;
    if (!cw::parse(f, m)) continue;
    ASSERT_TRUE(f.extended && !f.error && !f.remote);
    const auto fields = cw::split_id(f.id);
    ASSERT_EQ(fields.device_type, cw::kDeviceTypeMotorController);
    ASSERT_EQ(fields.manufacturer, cw::kManufacturerPuma);
    ASSERT_LE(static_cast<int>(m.api_class), 8);
    ASSERT_EQ(m.len, f.len);
    double v = 0.0;
    ASSERT_EQ(m.q16(v), f.len >= 4);
    ASSERT_EQ(m.q8(v), f.len >= 2);
    ASSERT_TRUE(std::isfinite(v));
  }
}

TEST(CanWheelsFuzz, ControllerSurvivesGarbageOnTheBus) {
  const std::uint64_t cases = labmm::test::case_count(300);
  const int periods_per_case = 10;
  Rng rng{labmm::test::seed() ^ 0xC0FFEE};
  BaseRig rig;
  ASSERT_TRUE(rig.run_until(BaseMode::kRunning, 40));
  for (std::uint64_t c = 0; c < cases; ++c) {
    for (int p = 0; p < periods_per_case; ++p) {
      const int n = static_cast<int>(rng.next() % 6);
      for (int i = 0; i < n; ++i) rig.drive_port.try_send(random_frame(rng, (rng.next() & 3) != 0));
      rig.drive(0.8, -0.4, 0.6, 1);
      for (const double sp : rig.controller.state().setpoint_radps) {
        ASSERT_TRUE(std::isfinite(sp)) << "case " << c;
        ASSERT_LE(std::fabs(sp), rig.config.max_wheel_radps + 1e-9) << "case " << c;
      }
      const auto& odom = rig.controller.odometry();
      ASSERT_TRUE(std::isfinite(odom.x_m) && std::isfinite(odom.y_m) &&
                  std::isfinite(odom.yaw_rad));
    }
  }
  // Garbage stops: a restart frame ends any bus-off it faked, a re-enable any failed
  // configuration; the base must run again.
  CanFrame restarted;
  restarted.error = true;
  restarted.id = cw::kCanErrorRestarted;
  rig.drive_port.try_send(restarted);
  rig.request_enable();
  bool running = false;
  for (int i = 0; i < 100 && !running; ++i) {
    rig.drive(0.3, 0.0, 0.0, 1);
    running = rig.controller.state().mode == BaseMode::kRunning;
  }
  ASSERT_TRUE(running) << "mode " << static_cast<int>(rig.controller.state().mode);
  rig.drive(0.3, 0.0, 0.0, 60);
  EXPECT_NEAR(rig.bus.wheel_speeds_radps()[0], 0.3 / rig.config.geometry.wheel_radius_m, 0.2);
}

}  // namespace
