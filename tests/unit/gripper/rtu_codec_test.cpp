// The RTU codec against the standard CRC check values and the example frames printed in the
// Robotiq manuals, then round trips and the ways a frame can be wrong.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <vector>

#include "labmm/drivers/gripper/rtu_codec.hpp"

namespace g = labmm::drivers::gripper;

namespace {

std::vector<std::uint8_t> bytes(std::initializer_list<int> v) {
  std::vector<std::uint8_t> out;
  for (int b : v) out.push_back(static_cast<std::uint8_t>(b));
  return out;
}

}  // namespace

TEST(RtuCodec, CrcMatchesTheStandardCheckValues) {
  const std::array<std::uint8_t, 9> digits{'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  EXPECT_EQ(g::crc16_modbus(digits), 0x4B37);  // CRC-16/MODBUS check value
  const auto read = bytes({0x01, 0x03, 0x00, 0x00, 0x00, 0x0A});
  EXPECT_EQ(g::crc16_modbus(read), 0xCDC5);  // sent C5 CD
}

TEST(RtuCodec, EncodesTheRobotiqManualExamples) {
  std::array<std::uint8_t, g::kRtuMaxFrame> out{};
  // Clear the command registers (first step of the activation).
  const std::array<std::uint16_t, 3> zeros{0, 0, 0};
  ASSERT_EQ(g::encode_write_request(9, 0x03E8, zeros, out), 15U);
  EXPECT_EQ(std::vector(out.begin(), out.begin() + 15),
            bytes({0x09, 0x10, 0x03, 0xE8, 0x00, 0x03, 0x06, 0, 0, 0, 0, 0, 0, 0x73, 0x30}));
  // rACT = 1.
  const std::array<std::uint16_t, 3> act{0x0100, 0, 0};
  ASSERT_EQ(g::encode_write_request(9, 0x03E8, act, out), 15U);
  EXPECT_EQ(out[13], 0x72);
  EXPECT_EQ(out[14], 0xE1);
  // Close at full speed and force.
  const std::array<std::uint16_t, 3> close{0x0900, 0x00FF, 0xFFFF};
  ASSERT_EQ(g::encode_write_request(9, 0x03E8, close, out), 15U);
  EXPECT_EQ(out[13], 0x42);
  EXPECT_EQ(out[14], 0x29);
  // Read the first status register, and the slave's answer to a write.
  ASSERT_EQ(g::encode_read_request(9, 0x07D0, 1, out), 8U);
  EXPECT_EQ(std::vector(out.begin(), out.begin() + 8),
            bytes({0x09, 0x03, 0x07, 0xD0, 0x00, 0x01, 0x85, 0xCF}));
  ASSERT_EQ(g::encode_write_response(9, 0x03E8, 3, out), 8U);
  EXPECT_EQ(std::vector(out.begin(), out.begin() + 8),
            bytes({0x09, 0x10, 0x03, 0xE8, 0x00, 0x03, 0x01, 0x30}));
}

TEST(RtuCodec, RequestsRoundTrip) {
  std::array<std::uint8_t, g::kRtuMaxFrame> out{};
  const std::array<std::uint16_t, 3> values{0x0900, 0x0080, 0x40C0};
  const std::size_t n = g::encode_write_request(9, 0x03E8, values, out);
  g::RtuFrame f;
  std::size_t len = 0;
  ASSERT_EQ(g::rtu_request_length(std::span(out.data(), 7)), n);
  ASSERT_EQ(g::parse_rtu_request(std::span(out.data(), n), f, len), g::RtuParse::kOk);
  EXPECT_EQ(len, n);
  EXPECT_EQ(f.slave, 9);
  EXPECT_EQ(f.function, g::kFunctionWriteMultiple);
  EXPECT_EQ(f.address, 0x03E8);
  EXPECT_EQ(f.count, 3);
  EXPECT_EQ(f.values[0], 0x0900);
  EXPECT_EQ(f.values[2], 0x40C0);

  const std::size_t r = g::encode_read_request(9, 0x07D0, 3, out);
  ASSERT_EQ(g::parse_rtu_request(std::span(out.data(), r), f, len), g::RtuParse::kOk);
  EXPECT_EQ(f.function, g::kFunctionReadHolding);
  EXPECT_EQ(f.address, 0x07D0);
  EXPECT_EQ(f.count, 3);
}

TEST(RtuCodec, ResponsesRoundTrip) {
  std::array<std::uint8_t, g::kRtuMaxFrame> out{};
  const std::array<std::uint16_t, 3> status{0xF900, 0x00FF, 0xBD00};
  const std::size_t n = g::encode_read_response(9, status, out);
  ASSERT_EQ(n, 11U);
  g::RtuFrame f;
  std::size_t len = 0;
  ASSERT_EQ(g::parse_rtu_response(std::span(out.data(), n), g::kFunctionReadHolding, f, len),
            g::RtuParse::kOk);
  EXPECT_EQ(f.count, 3);
  EXPECT_EQ(f.values[0], 0xF900);
  EXPECT_EQ(f.values[2], 0xBD00);

  const std::size_t e =
      g::encode_exception(9, g::kFunctionReadHolding, g::ModbusException::kIllegalDataAddress, out);
  ASSERT_EQ(e, 5U);
  ASSERT_EQ(g::parse_rtu_response(std::span(out.data(), e), g::kFunctionReadHolding, f, len),
            g::RtuParse::kOk);
  EXPECT_EQ(f.function, g::kFunctionReadHolding | g::kExceptionFlag);
  EXPECT_EQ(f.exception_code, 2);
}

TEST(RtuCodec, DetectsCorruptionTruncationAndBadLengths) {
  std::array<std::uint8_t, g::kRtuMaxFrame> out{};
  const std::array<std::uint16_t, 3> values{0x0900, 0x00FF, 0xFFFF};
  const std::size_t n = g::encode_write_request(9, 0x03E8, values, out);
  g::RtuFrame f;
  std::size_t len = 0;
  for (std::size_t i = 0; i < n; ++i) {
    auto copy = out;
    copy[i] ^= 0x01;
    const auto r = g::parse_rtu_request(std::span(copy.data(), n), f, len);
    // Flipping the byte count changes the framing; everything else must fail the CRC.
    if (i == 1 || i == 6) {
      EXPECT_NE(r, g::RtuParse::kOk) << "byte " << i;
    } else {
      EXPECT_EQ(r, g::RtuParse::kBadCrc) << "byte " << i;
    }
  }
  EXPECT_EQ(g::parse_rtu_request(std::span(out.data(), n - 1), f, len), g::RtuParse::kIncomplete);
  EXPECT_EQ(g::parse_rtu_request(std::span(out.data(), 1), f, len), g::RtuParse::kIncomplete);

  // A byte count that disagrees with the register count, with a valid CRC.
  auto bad = bytes({0x09, 0x10, 0x03, 0xE8, 0x00, 0x02, 0x06, 0, 0, 0, 0, 0, 0});
  const std::uint16_t crc = g::crc16_modbus(bad);
  bad.push_back(static_cast<std::uint8_t>(crc & 0xFF));
  bad.push_back(static_cast<std::uint8_t>(crc >> 8));
  EXPECT_EQ(g::parse_rtu_request(bad, f, len), g::RtuParse::kMalformed);

  // A response for another function, and an odd byte count.
  const std::size_t w = g::encode_write_response(9, 0x03E8, 3, out);
  EXPECT_EQ(g::parse_rtu_response(std::span(out.data(), w), g::kFunctionReadHolding, f, len),
            g::RtuParse::kMalformed);
  auto odd = bytes({0x09, 0x03, 0x03, 0, 0, 0});
  EXPECT_EQ(g::parse_rtu_response(odd, g::kFunctionReadHolding, f, len), g::RtuParse::kMalformed);
}

TEST(RtuCodec, UnknownFunctionsAreGapDelimited) {
  // Function 5 (write single coil), from a master that is not a gripper driver.
  auto frame = bytes({0x09, 0x05, 0x00, 0x01, 0xFF, 0x00});
  const std::uint16_t crc = g::crc16_modbus(frame);
  frame.push_back(static_cast<std::uint8_t>(crc & 0xFF));
  frame.push_back(static_cast<std::uint8_t>(crc >> 8));
  EXPECT_EQ(g::rtu_request_length(frame), 0U);
  g::RtuFrame f;
  std::size_t len = 0;
  ASSERT_EQ(g::parse_rtu_request(frame, f, len), g::RtuParse::kOk);
  EXPECT_EQ(f.function, 5);
  EXPECT_EQ(len, frame.size());
}

TEST(RtuCodec, EncodersRefuseWhatCannotBeAFrame) {
  std::array<std::uint8_t, g::kRtuMaxFrame> out{};
  EXPECT_EQ(g::encode_read_request(9, 0, 0, out), 0U);
  EXPECT_EQ(g::encode_read_request(9, 0, 126, out), 0U);
  std::array<std::uint8_t, 10> small{};
  const std::array<std::uint16_t, 3> values{1, 2, 3};
  EXPECT_EQ(g::encode_write_request(9, 0, values, small), 0U);
  EXPECT_EQ(g::encode_write_request(9, 0, std::span<const std::uint16_t>(), out), 0U);
}
