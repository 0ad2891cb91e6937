// Puma codec: identifiers against hand-computed values, every message the base sends or
// parses, fixed-point round trips and saturation.
#include "labmm/drivers/can_wheels/puma_codec.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>

#include "labmm/drivers/can_wheels/fixed_point.hpp"
#include "labmm/test/test_options.hpp"

namespace {

namespace cw = labmm::drivers::can_wheels;
using cw::ApiClass;
using labmm::core::runtime::CanFrame;

std::uint64_t splitmix(std::uint64_t& s) {
  std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

TEST(PumaIds, HandComputed) {
  // (2 << 24) | (2 << 16) | (class << 10) | (index << 6) | device
  EXPECT_EQ(cw::puma_id(ApiClass::kSpeed, cw::speed_api::kSet, 3), 0x02020483u);
  EXPECT_EQ(cw::puma_id(ApiClass::kStatus, cw::status_api::kSpeed, 5), 0x02021545u);
  EXPECT_EQ(cw::puma_id(ApiClass::kStatus, cw::status_api::kPower, 2), 0x02021602u);
  EXPECT_EQ(cw::puma_id(ApiClass::kConfiguration, cw::config_api::kEncoderLines, 4), 0x02021C44u);
  EXPECT_EQ(cw::system_id(cw::system_api::kHeartbeat), 0x140u);
  EXPECT_EQ(cw::system_id(cw::system_api::kHalt), 0x0u);
  const auto f = cw::split_id(0x02021545u);
  EXPECT_EQ(f.device_type, 2);
  EXPECT_EQ(f.manufacturer, 2);
  EXPECT_EQ(f.api_class, 5);
  EXPECT_EQ(f.api_index, 5);
  EXPECT_EQ(f.device, 5);
  // Every id fits in 29 bits and splits back into its fields.
  for (std::uint8_t c = 0; c <= 8; ++c) {
    for (std::uint8_t i = 0; i < 16; ++i) {
      for (std::uint8_t d = 0; d <= cw::kMaxDevice; ++d) {
        const std::uint32_t id = cw::puma_id(static_cast<ApiClass>(c), i, d);
        ASSERT_EQ(id & ~0x1FFFFFFFu, 0u);
        const auto s = cw::split_id(id);
        ASSERT_EQ(s.api_class, c);
        ASSERT_EQ(s.api_index, i);
        ASSERT_EQ(s.device, d);
        ASSERT_EQ(id & cw::kPumaFilterMask, cw::kPumaFilterId);
      }
    }
  }
}

TEST(FixedPoint, KnownValues) {
  EXPECT_EQ(cw::to_q16_16(1.0), 0x00010000);
  EXPECT_EQ(cw::to_q16_16(-1.5), -0x00018000);
  EXPECT_EQ(cw::to_q8_8(12.5), 0x0C80);
  EXPECT_EQ(cw::to_q8_8(-0.25), -0x40);
  EXPECT_EQ(cw::to_q16_16(std::numeric_limits<double>::quiet_NaN()), 0);
  EXPECT_EQ(cw::to_q16_16(1e12), std::numeric_limits<std::int32_t>::max());
  EXPECT_EQ(cw::to_q16_16(-1e12), std::numeric_limits<std::int32_t>::min());
  EXPECT_EQ(cw::to_q8_8(200.0), std::numeric_limits<std::int16_t>::max());
  EXPECT_EQ(cw::to_q8_8(-200.0), std::numeric_limits<std::int16_t>::min());
  std::uint8_t b[4];
  cw::put_le32(b, 0x12345678);
  EXPECT_EQ(b[0], 0x78);
  EXPECT_EQ(b[3], 0x12);
  EXPECT_EQ(cw::get_le32(b), 0x12345678);
  cw::put_le16(b, -2);
  EXPECT_EQ(b[0], 0xFE);
  EXPECT_EQ(b[1], 0xFF);
  EXPECT_EQ(cw::get_le16(b), -2);
}

TEST(FixedPoint, RandomRoundTrips) {
  std::uint64_t s = labmm::test::seed();
  const std::uint64_t cases = labmm::test::case_count(20000);
  for (std::uint64_t c = 0; c < cases; ++c) {
    // Raw -> value -> raw is exact for every representable value.
    const auto raw32 = static_cast<std::int32_t>(static_cast<std::uint32_t>(splitmix(s)));
    ASSERT_EQ(cw::to_q16_16(cw::from_q16_16(raw32)), raw32);
    const auto raw16 = static_cast<std::int16_t>(static_cast<std::uint16_t>(splitmix(s)));
    ASSERT_EQ(cw::to_q8_8(cw::from_q8_8(raw16)), raw16);
    // Value -> raw -> value is within half a step inside the range.
    const double v = (static_cast<double>(splitmix(s) >> 11) * 0x1.0p-53 - 0.5) * 60000.0;
    ASSERT_LE(std::fabs(cw::from_q16_16(cw::to_q16_16(v)) - v), 0.5 / 65536.0 + 1e-12);
    const double w = v / 500.0;  // +-60, inside 8.8's +-128
    ASSERT_LE(std::fabs(cw::from_q8_8(cw::to_q8_8(w)) - w), 0.5 / 256.0 + 1e-12);
    // Through a frame: encode a speed set and parse it back.
    cw::PumaMessage m;
    ASSERT_TRUE(cw::parse(cw::make_speed_set(3, v), m));
    double back = 0.0;
    ASSERT_TRUE(m.q16(back));
    ASSERT_LE(std::fabs(back - v), 0.5 / 65536.0 + 1e-12);
  }
}

TEST(PumaCodec, SpeedSetFrame) {
  // 1000.5 RPM = 0x03E88000 in 16.16, little-endian.
  const CanFrame f = cw::make_speed_set(5, 1000.5);
  EXPECT_TRUE(f.extended);
  EXPECT_FALSE(f.error);
  EXPECT_EQ(f.id, cw::puma_id(ApiClass::kSpeed, cw::speed_api::kSet, 5));
  ASSERT_EQ(f.len, 4);
  EXPECT_EQ(f.data[0], 0x00);
  EXPECT_EQ(f.data[1], 0x80);
  EXPECT_EQ(f.data[2], 0xE8);
  EXPECT_EQ(f.data[3], 0x03);
}

TEST(PumaCodec, EveryHostMessage) {
  struct Expect {
    CanFrame frame;
    ApiClass api_class;
    std::uint8_t index;
    std::uint8_t len;
  };
  const Expect all[] = {
      {cw::make_speed_enable(3, cw::speed_api::kReferenceEncoder), ApiClass::kSpeed,
       cw::speed_api::kEnable, 1},
      {cw::make_speed_disable(3), ApiClass::kSpeed, cw::speed_api::kDisable, 0},
      {cw::make_voltage_disable(3), ApiClass::kVoltage, cw::voltage_api::kDisable, 0},
      {cw::make_write_q16(ApiClass::kSpeed, cw::speed_api::kProportional, 3, 0.05),
       ApiClass::kSpeed, cw::speed_api::kProportional, 4},
      {cw::make_write_u16(ApiClass::kConfiguration, cw::config_api::kEncoderLines, 3, 1024),
       ApiClass::kConfiguration, cw::config_api::kEncoderLines, 2},
      {cw::make_write_u8(ApiClass::kSpeed, cw::speed_api::kReference, 3, 3), ApiClass::kSpeed,
       cw::speed_api::kReference, 1},
      {cw::make_clear_power_flag(3), ApiClass::kStatus, cw::status_api::kPower, 1},
      {cw::make_ack(3), ApiClass::kAck, 0, 0},
      {cw::make_read(ApiClass::kConfiguration, cw::config_api::kEncoderLines, 3),
       ApiClass::kConfiguration, cw::config_api::kEncoderLines, 0},
  };
  for (const Expect& e : all) {
    cw::PumaMessage m;
    ASSERT_TRUE(cw::parse(e.frame, m));
    EXPECT_EQ(m.api_class, e.api_class);
    EXPECT_EQ(m.api_index, e.index);
    EXPECT_EQ(m.device, 3);
    EXPECT_EQ(m.len, e.len);
  }
  std::uint16_t lines = 0;
  cw::PumaMessage m;
  ASSERT_TRUE(cw::parse(all[4].frame, m));
  ASSERT_TRUE(m.u16(lines));
  EXPECT_EQ(lines, 1024);
  ASSERT_TRUE(cw::parse(all[0].frame, m));
  EXPECT_EQ(m.data[0], 3);
  // Every status poll is a zero-length read on the status class.
  for (std::uint8_t i = 0; i <= cw::status_api::kOutputVolts; ++i) {
    ASSERT_TRUE(cw::parse(cw::make_status_poll(i, 4), m));
    EXPECT_TRUE(m.is_read());
    EXPECT_EQ(m.api_index, i);
    EXPECT_EQ(m.device, 4);
  }
  // System messages are not motor-controller frames, and parse as system frames.
  std::uint8_t index = 0;
  std::uint8_t device = 9;
  EXPECT_FALSE(cw::parse(cw::make_system(cw::system_api::kHeartbeat), m));
  ASSERT_TRUE(cw::is_system_frame(cw::make_system(cw::system_api::kHeartbeat), index, device));
  EXPECT_EQ(index, cw::system_api::kHeartbeat);
  EXPECT_EQ(device, 0);
  ASSERT_TRUE(cw::is_system_frame(cw::make_system(cw::system_api::kHalt, 5), index, device));
  EXPECT_EQ(index, cw::system_api::kHalt);
  EXPECT_EQ(device, 5);
}

TEST(PumaCodec, DriveAnswers) {
  std::uint8_t p[4];
  cw::put_le16(p, cw::to_q8_8(47.75));
  cw::PumaMessage m;
  ASSERT_TRUE(
      cw::parse(cw::make_frame(ApiClass::kStatus, cw::status_api::kBusVoltage, 2, p, 2), m));
  double v = 0.0;
  ASSERT_TRUE(m.q8(v));
  EXPECT_DOUBLE_EQ(v, 47.75);
  EXPECT_FALSE(m.q16(v));  // too short for 16.16
  cw::put_le32(p, cw::to_q16_16(-12.25));
  ASSERT_TRUE(cw::parse(cw::make_frame(ApiClass::kStatus, cw::status_api::kPosition, 2, p, 4), m));
  ASSERT_TRUE(m.q16(v));
  EXPECT_DOUBLE_EQ(v, -12.25);
  std::uint8_t flag = 0;
  const std::uint8_t one = 1;
  ASSERT_TRUE(cw::parse(cw::make_frame(ApiClass::kStatus, cw::status_api::kPower, 2, &one, 1), m));
  ASSERT_TRUE(m.u8(flag));
  EXPECT_EQ(flag, 1);
}

TEST(PumaCodec, RejectsForeignFrames) {
  cw::PumaMessage m;
  CanFrame f = cw::make_speed_set(3, 1.0);
  f.extended = false;
  EXPECT_FALSE(cw::parse(f, m));
  f = cw::make_speed_set(3, 1.0);
  f.error = true;
  EXPECT_FALSE(cw::parse(f, m));
  f = cw::make_speed_set(3, 1.0);
  f.remote = true;
  EXPECT_FALSE(cw::parse(f, m));
  f = cw::make_speed_set(3, 1.0);
  f.id = (f.id & 0x0000FFFFu) | (3u << 16) | (2u << 24);  // another manufacturer
  EXPECT_FALSE(cw::parse(f, m));
  f.id = (f.id & 0x0000FFFFu) | (2u << 16) | (1u << 24);  // another device type
  EXPECT_FALSE(cw::parse(f, m));
  f.id = (2u << 24) | (2u << 16) | (9u << 10);  // class 9 does not exist
  EXPECT_FALSE(cw::parse(f, m));
}

TEST(PumaCodec, GearConversions) {
  // 1 wheel rad/s through a 79:1 gear is 79 x 60 / 2 pi motor RPM.
  EXPECT_NEAR(cw::wheel_radps_to_motor_rpm(1.0, 79.0), 754.3944, 1e-3);
  EXPECT_NEAR(cw::motor_rpm_to_wheel_radps(cw::wheel_radps_to_motor_rpm(3.3, 79.0), 79.0), 3.3,
              1e-12);
  EXPECT_NEAR(cw::motor_rev_to_wheel_rad(79.0, 79.0), 6.283185307179586, 1e-12);
}

}  // namespace
