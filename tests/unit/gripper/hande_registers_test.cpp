// The Hand-E register layout (bits and bytes as in the manual) and the SI scaling.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "labmm/drivers/gripper/hande_faults.hpp"
#include "labmm/drivers/gripper/hande_registers.hpp"

namespace g = labmm::drivers::gripper;
using labmm::core::runtime::GripperRecovery;

TEST(HandeRegisters, CommandBytesSitWhereTheManualSays) {
  g::HandeCommand c;
  c.activate = true;
  c.go_to = true;
  c.position = 0xFF;
  c.speed = 0x40;
  c.force = 0xC0;
  const auto r = g::encode_command(c);
  EXPECT_EQ(r[0], 0x0900);  // byte 0 = rACT | rGTO, byte 1 reserved
  EXPECT_EQ(r[1], 0x00FF);  // byte 2 reserved, byte 3 rPR
  EXPECT_EQ(r[2], 0x40C0);  // byte 4 rSP, byte 5 rFR
  const auto back = g::decode_command(r);
  EXPECT_TRUE(back.activate);
  EXPECT_TRUE(back.go_to);
  EXPECT_FALSE(back.automatic_release);
  EXPECT_EQ(back.position, 0xFF);
  EXPECT_EQ(back.speed, 0x40);
  EXPECT_EQ(back.force, 0xC0);
}

TEST(HandeRegisters, StatusBitsDecode) {
  // gOBJ = 2 (held), gSTA = 3, gGTO, gACT: 0b10'11'1'00'1 = 0xB9; fault 0x0E with kFLT 0x3.
  const g::RegisterBlock r{0xB900, 0x3EA0, 0x7F2C};
  const auto s = g::decode_status(r);
  EXPECT_TRUE(s.activated_echo);
  EXPECT_TRUE(s.go_to_echo);
  EXPECT_EQ(s.sta, 3);
  EXPECT_EQ(s.obj, 2);
  EXPECT_EQ(s.gflt, 0x0E);
  EXPECT_EQ(s.kflt, 0x3);
  EXPECT_EQ(s.position_echo, 0xA0);
  EXPECT_EQ(s.position, 0x7F);
  EXPECT_EQ(s.current, 0x2C);
  EXPECT_EQ(g::encode_status(s), r);
}

TEST(HandeRegisters, ScalingMapsTheRangesOntoBytes) {
  const g::HandeConfig c;
  EXPECT_EQ(g::opening_to_byte(c, 0.050), 0);    // fully open
  EXPECT_EQ(g::opening_to_byte(c, 0.0), 255);    // fully closed
  EXPECT_EQ(g::opening_to_byte(c, 0.025), 127);  // 127.5 rounds to the open side
  EXPECT_DOUBLE_EQ(g::byte_to_opening(c, 0), 0.050);
  EXPECT_DOUBLE_EQ(g::byte_to_opening(c, 255), 0.0);
  EXPECT_EQ(g::speed_to_byte(c, 0.020), 0);
  EXPECT_EQ(g::speed_to_byte(c, 0.150), 255);
  EXPECT_EQ(g::force_to_byte(c, 20.0), 0);
  EXPECT_EQ(g::force_to_byte(c, 185.0), 255);
  EXPECT_EQ(g::force_to_byte(c, 1000.0), 255);  // clamped
  // Every byte round-trips exactly, and SI values within half a step.
  for (int b = 0; b < 256; ++b) {
    const auto u = static_cast<std::uint8_t>(b);
    EXPECT_EQ(g::opening_to_byte(c, g::byte_to_opening(c, u)), u);
    EXPECT_EQ(g::speed_to_byte(c, g::byte_to_speed(c, u)), u);
    EXPECT_EQ(g::force_to_byte(c, g::byte_to_force(c, u)), u);
  }
  const double step_n = (185.0 - 20.0) / 255.0;
  EXPECT_LE(std::abs(g::byte_to_force(c, g::force_to_byte(c, 60.0)) - 60.0), step_n / 2 + 1e-12);
  EXPECT_TRUE(g::in_range(0.05, 0.0, 0.05));
  EXPECT_FALSE(g::in_range(0.0501, 0.0, 0.05));
  EXPECT_FALSE(g::in_range(std::nan(""), 0.0, 0.05));
}

TEST(HandeFaults, EachFaultHasAMessageAndItsRecovery) {
  EXPECT_FALSE(g::is_major_fault(0x09));
  for (int f = 0x0A; f <= 0x0F; ++f) EXPECT_TRUE(g::is_major_fault(static_cast<std::uint8_t>(f)));
  EXPECT_EQ(g::recovery_for(0x00), GripperRecovery::kNone);
  EXPECT_EQ(g::recovery_for(0x05), GripperRecovery::kActivate);
  EXPECT_EQ(g::recovery_for(0x07), GripperRecovery::kActivate);
  EXPECT_EQ(g::recovery_for(0x08), GripperRecovery::kWait);
  EXPECT_EQ(g::recovery_for(0x09), GripperRecovery::kResend);
  EXPECT_EQ(g::recovery_for(0x0E), GripperRecovery::kReactivate);
  EXPECT_EQ(g::recovery_for(0x0D), GripperRecovery::kReactivate);
  EXPECT_EQ(g::recovery_for(0x0A), GripperRecovery::kCheckHardware);
  EXPECT_NE(std::string(g::gflt_message(0x0E)).find("overcurrent"), std::string::npos);
  EXPECT_NE(std::string(g::gflt_message(0x08)).find("temperature"), std::string::npos);
}
