#pragma once
// Modbus RTU frames for the two function codes a Robotiq gripper speaks (3: read holding
// registers, 16: write multiple registers) and exception responses. Used by the simulated Hand-E
// (the slave side) and the in-process simulation port (the master side); on the robot libmodbus
// frames the master side. Frame = slave id, function, data, CRC-16/MODBUS (low byte first).
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "labmm/core/runtime/hal/register_port.hpp"

namespace labmm::drivers::gripper {

inline constexpr std::size_t kRtuMaxFrame = 256;  // Modbus RTU ADU limit
inline constexpr std::uint8_t kFunctionReadHolding = 3;
inline constexpr std::uint8_t kFunctionWriteMultiple = 16;
inline constexpr std::uint8_t kExceptionFlag = 0x80;
// Protocol limits of one request (Modbus application protocol v1.1b3, 6.3 and 6.12).
inline constexpr std::uint16_t kMaxReadCount = 125;
inline constexpr std::uint16_t kMaxWriteCount = 123;

enum class ModbusException : std::uint8_t {
  kIllegalFunction = 1,
  kIllegalDataAddress = 2,
  kIllegalDataValue = 3,
  kServerDeviceFailure = 4,
};

// CRC-16/MODBUS (poly 0xA001 reflected, init 0xFFFF). Transmitted low byte first.
std::uint16_t crc16_modbus(std::span<const std::uint8_t> bytes);

enum class RtuParse : std::uint8_t {
  kOk,
  kIncomplete,  // more bytes are needed to tell
  kBadCrc,      // the frame is complete but its CRC does not match
  kMalformed,   // cannot be a frame of this kind (length fields disagree, unknown function, ...)
};

// One decoded frame, a request or a response.
struct RtuFrame {
  std::uint8_t slave = 0;
  std::uint8_t function = 0;  // with kExceptionFlag set for an exception response
  std::uint16_t address = 0;  // requests and write responses
  std::uint16_t count = 0;    // registers asked / written / returned
  std::uint8_t exception_code = 0;
  // Register values (write requests, read responses). Only the first kMaxRegisters are kept.
  std::array<std::uint16_t, core::runtime::kMaxRegisters> values{};
};

// Length of the request frame that starts at `bytes`, or 0 while it cannot be told yet (too
// few bytes) or cannot be told at all (a function other than 3 and 16: the frame then ends at
// the inter-frame silence).
std::size_t rtu_request_length(std::span<const std::uint8_t> bytes);

// Parses the request at the start of `bytes`. Functions 3 and 16 are framed by their length;
// any other function takes the whole of `bytes` as the frame (a gap-delimited frame). On kOk,
// `length` is the frame's size in bytes.
RtuParse parse_rtu_request(std::span<const std::uint8_t> bytes, RtuFrame& out, std::size_t& length);

// Parses the response to a request of `function` at the start of `bytes`.
RtuParse parse_rtu_response(std::span<const std::uint8_t> bytes, std::uint8_t function,
                            RtuFrame& out, std::size_t& length);

// Encoders write one frame into `out` and return its length, or 0 when `out` is too small or
// the arguments cannot form a frame.
std::size_t encode_read_request(std::uint8_t slave, std::uint16_t address, std::uint16_t count,
                                std::span<std::uint8_t> out);
std::size_t encode_write_request(std::uint8_t slave, std::uint16_t address,
                                 std::span<const std::uint16_t> values,
                                 std::span<std::uint8_t> out);
std::size_t encode_read_response(std::uint8_t slave, std::span<const std::uint16_t> values,
                                 std::span<std::uint8_t> out);
std::size_t encode_write_response(std::uint8_t slave, std::uint16_t address, std::uint16_t count,
                                  std::span<std::uint8_t> out);
std::size_t encode_exception(std::uint8_t slave, std::uint8_t function, ModbusException code,
                             std::span<std::uint8_t> out);

}  // namespace labmm::drivers::gripper
