#include "labmm/drivers/gripper/rtu_codec.hpp"

#include <algorithm>

namespace labmm::drivers::gripper {
namespace {

constexpr std::size_t kCrcBytes = 2;

std::uint16_t be16(std::span<const std::uint8_t> b, std::size_t at) {
  return static_cast<std::uint16_t>((b[at] << 8) | b[at + 1]);
}

void put_be16(std::span<std::uint8_t> b, std::size_t at, std::uint16_t v) {
  b[at] = static_cast<std::uint8_t>(v >> 8);
  b[at + 1] = static_cast<std::uint8_t>(v & 0xFF);
}

// Appends the CRC to the `body` bytes already in out; returns the frame length.
std::size_t seal(std::span<std::uint8_t> out, std::size_t body) {
  const std::uint16_t crc = crc16_modbus(out.first(body));
  out[body] = static_cast<std::uint8_t>(crc & 0xFF);
  out[body + 1] = static_cast<std::uint8_t>(crc >> 8);
  return body + kCrcBytes;
}

bool crc_ok(std::span<const std::uint8_t> frame) {
  const std::size_t body = frame.size() - kCrcBytes;
  const std::uint16_t got = static_cast<std::uint16_t>(frame[body] | (frame[body + 1] << 8));
  return crc16_modbus(frame.first(body)) == got;
}

void read_values(std::span<const std::uint8_t> b, std::size_t at, std::uint16_t count,
                 RtuFrame& out) {
  const std::size_t kept = std::min<std::size_t>(count, out.values.size());
  for (std::size_t i = 0; i < kept; ++i) out.values[i] = be16(b, at + 2 * i);
}

// The CRC table, built at compile time (reflected polynomial 0xA001).
constexpr std::array<std::uint16_t, 256> make_crc_table() {
  std::array<std::uint16_t, 256> t{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint16_t c = static_cast<std::uint16_t>(i);
    for (int k = 0; k < 8; ++k) {
      c = (c & 1U) != 0 ? static_cast<std::uint16_t>((c >> 1) ^ 0xA001U)
                        : static_cast<std::uint16_t>(c >> 1);
    }
    t[i] = c;
  }
  return t;
}
constexpr auto kCrcTable = make_crc_table();

}  // namespace

std::uint16_t crc16_modbus(std::span<const std::uint8_t> bytes) {
  std::uint16_t crc = 0xFFFF;
  for (const std::uint8_t b : bytes) {
    crc = static_cast<std::uint16_t>((crc >> 8) ^ kCrcTable[(crc ^ b) & 0xFFU]);
  }
  return crc;
}

std::size_t rtu_request_length(std::span<const std::uint8_t> bytes) {
  if (bytes.size() < 2) return 0;
  switch (bytes[1]) {
    case kFunctionReadHolding:
      return 8;  // slave, fc, address(2), count(2), crc(2)
    case kFunctionWriteMultiple:
      // slave, fc, address(2), count(2), byte count, data(n), crc(2)
      return bytes.size() < 7 ? 0 : 9 + static_cast<std::size_t>(bytes[6]);
    default:
      return 0;
  }
}

RtuParse parse_rtu_request(std::span<const std::uint8_t> bytes, RtuFrame& out,
                           std::size_t& length) {
  if (bytes.size() < 2) return RtuParse::kIncomplete;
  const std::uint8_t function = bytes[1];
  std::size_t need = 0;
  if (function == kFunctionReadHolding || function == kFunctionWriteMultiple) {
    need = rtu_request_length(bytes);
    if (need == 0 || bytes.size() < need) return RtuParse::kIncomplete;
  } else {
    // Unknown length: the caller hands over one gap-delimited frame.
    if (bytes.size() < 4) return RtuParse::kIncomplete;
    if (bytes.size() > kRtuMaxFrame) return RtuParse::kMalformed;
    need = bytes.size();
  }
  const auto frame = bytes.first(need);
  if (!crc_ok(frame)) return RtuParse::kBadCrc;
  out = RtuFrame{};
  out.slave = frame[0];
  out.function = function;
  if (function == kFunctionReadHolding) {
    out.address = be16(frame, 2);
    out.count = be16(frame, 4);
  } else if (function == kFunctionWriteMultiple) {
    out.address = be16(frame, 2);
    out.count = be16(frame, 4);
    // The byte count must say exactly count registers.
    if (static_cast<std::size_t>(frame[6]) != 2U * out.count) return RtuParse::kMalformed;
    read_values(frame, 7, out.count, out);
  }
  length = need;
  return RtuParse::kOk;
}

RtuParse parse_rtu_response(std::span<const std::uint8_t> bytes, std::uint8_t function,
                            RtuFrame& out, std::size_t& length) {
  if (bytes.size() < 2) return RtuParse::kIncomplete;
  const std::uint8_t got = bytes[1];
  std::size_t need = 0;
  if (got == (function | kExceptionFlag)) {
    need = 5;  // slave, fc|0x80, code, crc(2)
  } else if (got != function) {
    return RtuParse::kMalformed;
  } else if (function == kFunctionReadHolding) {
    if (bytes.size() < 3) return RtuParse::kIncomplete;
    if (bytes[2] % 2 != 0) return RtuParse::kMalformed;
    need = 5 + static_cast<std::size_t>(bytes[2]);
  } else if (function == kFunctionWriteMultiple) {
    need = 8;  // slave, fc, address(2), count(2), crc(2)
  } else {
    return RtuParse::kMalformed;
  }
  if (bytes.size() < need) return RtuParse::kIncomplete;
  const auto frame = bytes.first(need);
  if (!crc_ok(frame)) return RtuParse::kBadCrc;
  out = RtuFrame{};
  out.slave = frame[0];
  out.function = got;
  if ((got & kExceptionFlag) != 0) {
    out.exception_code = frame[2];
  } else if (function == kFunctionReadHolding) {
    out.count = static_cast<std::uint16_t>(frame[2] / 2);
    read_values(frame, 3, out.count, out);
  } else {
    out.address = be16(frame, 2);
    out.count = be16(frame, 4);
  }
  length = need;
  return RtuParse::kOk;
}

std::size_t encode_read_request(std::uint8_t slave, std::uint16_t address, std::uint16_t count,
                                std::span<std::uint8_t> out) {
  if (out.size() < 8 || count == 0 || count > kMaxReadCount) return 0;
  out[0] = slave;
  out[1] = kFunctionReadHolding;
  put_be16(out, 2, address);
  put_be16(out, 4, count);
  return seal(out, 6);
}

std::size_t encode_write_request(std::uint8_t slave, std::uint16_t address,
                                 std::span<const std::uint16_t> values,
                                 std::span<std::uint8_t> out) {
  const std::size_t n = values.size();
  if (n == 0 || n > kMaxWriteCount || out.size() < 9 + 2 * n) return 0;
  out[0] = slave;
  out[1] = kFunctionWriteMultiple;
  put_be16(out, 2, address);
  put_be16(out, 4, static_cast<std::uint16_t>(n));
  out[6] = static_cast<std::uint8_t>(2 * n);
  for (std::size_t i = 0; i < n; ++i) put_be16(out, 7 + 2 * i, values[i]);
  return seal(out, 7 + 2 * n);
}

std::size_t encode_read_response(std::uint8_t slave, std::span<const std::uint16_t> values,
                                 std::span<std::uint8_t> out) {
  const std::size_t n = values.size();
  if (n == 0 || n > kMaxReadCount || out.size() < 5 + 2 * n) return 0;
  out[0] = slave;
  out[1] = kFunctionReadHolding;
  out[2] = static_cast<std::uint8_t>(2 * n);
  for (std::size_t i = 0; i < n; ++i) put_be16(out, 3 + 2 * i, values[i]);
  return seal(out, 3 + 2 * n);
}

std::size_t encode_write_response(std::uint8_t slave, std::uint16_t address, std::uint16_t count,
                                  std::span<std::uint8_t> out) {
  if (out.size() < 8) return 0;
  out[0] = slave;
  out[1] = kFunctionWriteMultiple;
  put_be16(out, 2, address);
  put_be16(out, 4, count);
  return seal(out, 6);
}

std::size_t encode_exception(std::uint8_t slave, std::uint8_t function, ModbusException code,
                             std::span<std::uint8_t> out) {
  if (out.size() < 5) return 0;
  out[0] = slave;
  out[1] = static_cast<std::uint8_t>(function | kExceptionFlag);
  out[2] = static_cast<std::uint8_t>(code);
  return seal(out, 3);
}

}  // namespace labmm::drivers::gripper
