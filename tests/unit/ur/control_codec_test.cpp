// Reverse (32 B), trajectory point (84 B), script command (112 B) and result messages.
#include <gtest/gtest.h>

#include <array>
#include <limits>

#include "labmm/drivers/ur/control_codec.hpp"

namespace {
namespace control = labmm::drivers::ur::control;

TEST(ControlCodec, ReverseMessageLayout) {
  control::ReverseMessage m;
  m.read_timeout_ms = 20;
  m.values = {0.1, -0.2, 1.5, -3.14159, 0.0, 2e-6};
  m.mode = control::ControlMode::kServoj;
  std::array<std::byte, 32> b{};
  ASSERT_EQ(control::write_reverse(b, m), 32U);
  EXPECT_EQ(b[3], std::byte{20});  // big-endian int32 20
  EXPECT_EQ(b[31], std::byte{1});  // SERVOJ
  // q[0] = 0.1 * 1e6 = 100000 = 0x000186A0
  EXPECT_EQ(b[4], std::byte{0x00});
  EXPECT_EQ(b[5], std::byte{0x01});
  EXPECT_EQ(b[6], std::byte{0x86});
  EXPECT_EQ(b[7], std::byte{0xA0});
  const auto p = control::parse_reverse(b);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->read_timeout_ms, 20);
  EXPECT_EQ(p->mode, control::ControlMode::kServoj);
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_NEAR(p->values[i], m.values[i], 0.5e-6);
  }
  b[31] = std::byte{9};  // no such control mode
  EXPECT_FALSE(control::parse_reverse(b));
  EXPECT_FALSE(control::parse_reverse(std::span<const std::byte>(b).first(31)));
}

TEST(ControlCodec, StoppedAndNegativeValues) {
  control::ReverseMessage m;
  m.mode = control::ControlMode::kStopped;
  m.values[0] = -1.0;
  std::array<std::byte, 32> b{};
  control::write_reverse(b, m);
  const auto p = control::parse_reverse(b);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->mode, control::ControlMode::kStopped);
  EXPECT_EQ(p->values[0], -1.0);
}

TEST(ControlCodec, ForwardCarriesPlainIntegers) {
  control::ReverseMessage m;
  m.mode = control::ControlMode::kForward;
  m.read_timeout_ms = 200;
  m.values[0] = 1;  // START
  m.values[1] = 3;  // points
  std::array<std::byte, 32> b{};
  control::write_reverse(b, m);
  EXPECT_EQ(b[7], std::byte{1});
  EXPECT_EQ(b[11], std::byte{3});
  const auto p = control::parse_reverse(b);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->values[0], 1.0);
  EXPECT_EQ(p->values[1], 3.0);
}

TEST(ControlCodec, FixedPointSaturatesAndMapsNanToZero) {
  EXPECT_EQ(control::to_fixed(1e9, 1e6), std::numeric_limits<std::int32_t>::max());
  EXPECT_EQ(control::to_fixed(-1e9, 1e6), std::numeric_limits<std::int32_t>::min());
  EXPECT_EQ(control::to_fixed(std::numeric_limits<double>::quiet_NaN(), 1e6), 0);
  EXPECT_EQ(control::to_fixed(-0.0000015, 1e6), -2);
}

TEST(ControlCodec, TrajectoryPointRoundTrip) {
  control::TrajectoryPoint p;
  p.target = {1, 2, 3, -1, -2, -3};
  p.block2 = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6};
  p.block3 = {1.0, 1.4, 0, 0, 0, 0};
  p.duration_s = 2.5;
  p.blend_radius_m = 0.01;
  p.motion_type = 51;
  std::array<std::byte, 84> b{};
  ASSERT_EQ(control::write_trajectory_point(b, p), 84U);
  const auto q = control::parse_trajectory_point(b);
  ASSERT_TRUE(q);
  EXPECT_EQ(q->target, p.target);
  EXPECT_NEAR(q->block2[5], 0.6, 1e-6);
  EXPECT_EQ(q->duration_s, 2.5);
  EXPECT_NEAR(q->blend_radius_m, 0.01, 1e-9);
  EXPECT_EQ(q->motion_type, 51);
}

TEST(ControlCodec, ScriptCommandAndResult) {
  control::ScriptCommand c;
  c.command = 1;  // set_payload
  c.args[0] = 1.2;
  c.args[3] = -0.05;
  std::array<std::byte, 112> b{};
  ASSERT_EQ(control::write_script_command(b, c), 112U);
  const auto d = control::parse_script_command(b);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->command, 1);
  EXPECT_EQ(d->args[0], 1.2);
  EXPECT_EQ(d->args[3], -0.05);
  b[3] = std::byte{13};
  EXPECT_FALSE(control::parse_script_command(b));
  std::array<std::byte, 4> r{};
  ASSERT_EQ(control::write_result(r, 2), 4U);
  EXPECT_EQ(control::parse_result(r), 2);
}

}  // namespace
