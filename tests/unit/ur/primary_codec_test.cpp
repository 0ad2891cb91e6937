// Primary interface codec: ROBOT_STATE sub-packages and the ROBOT_MESSAGE kinds used.
#include <gtest/gtest.h>

#include <array>

#include "labmm/drivers/ur/primary_codec.hpp"
#include "labmm/drivers/ur/wire.hpp"

namespace {
namespace primary = labmm::drivers::ur::primary;

std::array<std::byte, 8192> buf;

primary::FrameView frame_of(std::size_t n) {
  primary::FrameView f;
  std::size_t used = 0;
  EXPECT_EQ(primary::next_frame(std::span<const std::byte>(buf).first(n), f, used),
            primary::FrameResult::kFrame);
  EXPECT_EQ(used, n);
  return f;
}

primary::ConfigurationData config() {
  primary::ConfigurationData c;
  for (std::size_t i = 0; i < 6; ++i) {
    c.joint_min_rad[i] = -6.28 - i;
    c.joint_max_rad[i] = 6.28 + i;
    c.joint_vmax_rad_s[i] = 3.14;
    c.joint_amax_rad_s2[i] = 40.0 + i;
    c.dh_a_m[i] = 0.1 * i;
    c.dh_d_m[i] = 0.2 * i;
    c.dh_alpha_rad[i] = 0.3 * i;
    c.dh_theta_rad[i] = 0.001 * i;
  }
  c.eq_radius = 0.075;
  c.robot_type = 2;
  c.masterboard_version = 3;
  return c;
}

TEST(PrimaryCodec, RobotStateRoundTripsModeConfigAndKinematics) {
  primary::RobotModeData m;
  m.timestamp = 123456789;
  m.power_on = true;
  m.protective_stopped = true;
  m.program_running = true;
  m.robot_mode = 7;
  m.speed_scaling = 0.5;
  primary::KinematicsInfo k;
  k.checksum = {1, 2, 3, 4, 5, 6};
  k.dh_d_m = {0.1625, 0, 0, 0.1333, 0.0997, 0.0996};
  k.calibration_status = 2;
  const auto c = config();
  const auto n = primary::write_robot_state(buf, m, &c, &k);
  // 5 header + (5 + 41) mode + (5 + 220) kinematics + (5 + 440) configuration
  ASSERT_EQ(n, 5U + 46U + 225U + 445U);
  const auto f = frame_of(n);
  EXPECT_EQ(f.type, primary::kRobotState);
  primary::RobotState s;
  ASSERT_TRUE(primary::parse_robot_state(f.payload, s));
  ASSERT_TRUE(s.has_mode && s.has_config && s.has_kinematics);
  EXPECT_EQ(s.mode.timestamp, 123456789U);
  EXPECT_TRUE(s.mode.power_on);
  EXPECT_TRUE(s.mode.protective_stopped);
  EXPECT_FALSE(s.mode.estopped);
  EXPECT_EQ(s.mode.robot_mode, 7);
  EXPECT_EQ(s.mode.speed_scaling, 0.5);
  EXPECT_EQ(s.config.joint_amax_rad_s2[5], 45.0);
  EXPECT_EQ(s.config.dh_alpha_rad[2], 0.3 * 2);
  EXPECT_EQ(s.config.robot_type, 2);
  EXPECT_EQ(s.kinematics.dh_d_m[0], 0.1625);
  EXPECT_EQ(s.kinematics.checksum[5], 6U);
  EXPECT_EQ(s.kinematics.calibration_status, 2U);
}

TEST(PrimaryCodec, UnknownSubPackagesAreSkippedByLength) {
  std::array<std::byte, 64> p{};
  labmm::drivers::ur::BeWriter w(p);
  w.u32(9);  // Joint data, 4 bytes of body we do not parse
  w.u8(primary::kJointData);
  w.u32(0xDEADBEEF);
  const std::size_t at = w.size();
  w.u32(5 + 41);
  w.u8(primary::kRobotModeData);
  w.u64(42);
  for (int i = 0; i < 7; ++i) {
    w.u8(0);
  }
  w.i8(5);
  w.u8(0);
  w.f64(1.0);
  w.f64(1.0);
  w.f64(1.0);
  ASSERT_EQ(w.size(), at + 46);
  primary::RobotState s;
  ASSERT_TRUE(primary::parse_robot_state(w.written(), s));
  EXPECT_TRUE(s.has_mode);
  EXPECT_EQ(s.mode.robot_mode, 5);
  // A sub-package length past the end is an error.
  p[3] = std::byte{200};
  EXPECT_FALSE(primary::parse_robot_state(w.written(), s));
}

TEST(PrimaryCodec, VersionMessage) {
  primary::VersionMessage v{"URControl", 5, 15, 2, 1234, "01-01-2024"};
  const auto f = frame_of(primary::write_version(buf, 99, v));
  EXPECT_EQ(f.type, primary::kRobotMessage);
  const auto m = primary::parse_robot_message(f.payload);
  ASSERT_TRUE(m);
  EXPECT_EQ(m->timestamp, 99U);
  EXPECT_EQ(m->type, primary::kVersion);
  const auto p = primary::parse_version(m->body);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->project_name, "URControl");
  EXPECT_EQ(p->major, 5);
  EXPECT_EQ(p->minor, 15);
  EXPECT_EQ(p->bugfix, 2);
  EXPECT_EQ(p->build, 1234);
  EXPECT_EQ(p->build_date, "01-01-2024");
}

TEST(PrimaryCodec, KeyErrorCodeAndRuntimeExceptionMessages) {
  auto m = primary::parse_robot_message(
      frame_of(primary::write_key(buf, 1, {7, 8, "PROGRAM_XXX_STARTED", "externalControl"}))
          .payload);
  ASSERT_TRUE(m && m->type == primary::kKey);
  const auto k = primary::parse_key(m->body);
  ASSERT_TRUE(k);
  EXPECT_EQ(k->code, 7);
  EXPECT_EQ(k->title, "PROGRAM_XXX_STARTED");
  EXPECT_EQ(k->text, "externalControl");
  m = primary::parse_robot_message(
      frame_of(primary::write_error_code(buf, 2, {210, 3, 1, 4, 5, "C210"})).payload);
  ASSERT_TRUE(m && m->type == primary::kErrorCode);
  const auto e = primary::parse_error_code(m->body);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->code, 210);
  EXPECT_EQ(e->data, 5U);
  EXPECT_EQ(e->text, "C210");
  m = primary::parse_robot_message(
      frame_of(primary::write_runtime_exception(buf, 3, {12, 4, "boom"})).payload);
  ASSERT_TRUE(m && m->type == primary::kRuntimeException);
  const auto r = primary::parse_runtime_exception(m->body);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->line, 12U);
  EXPECT_EQ(r->text, "boom");
}

TEST(PrimaryCodec, TruncatedBodiesAreRejected) {
  const auto c = config();
  std::array<std::byte, 1024> b{};
  labmm::drivers::ur::BeWriter w(b);
  EXPECT_FALSE(primary::parse_configuration_data(std::span<const std::byte>(b).first(439)));
  EXPECT_TRUE(primary::parse_configuration_data(std::span<const std::byte>(b).first(440)));
  EXPECT_FALSE(primary::parse_kinematics_info(std::span<const std::byte>(b).first(219)));
  EXPECT_FALSE(primary::parse_robot_mode_data(std::span<const std::byte>(b).first(40)));
  EXPECT_FALSE(primary::parse_version(std::span<const std::byte>(b).first(3)));
  (void)c;
  (void)w;
}

}  // namespace
