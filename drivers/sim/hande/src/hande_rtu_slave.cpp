#include "labmm/drivers/sim/hande/hande_rtu_slave.hpp"

#include <array>

namespace labmm::drivers::sim {

namespace g = gripper;

std::size_t HandeRtuSlave::handle(std::span<const std::uint8_t> frame, std::int64_t now_ns,
                                  std::span<std::uint8_t> response) {
  g::RtuFrame req;
  std::size_t length = 0;
  const g::RtuParse parsed = g::parse_rtu_request(frame, req, length);
  if (parsed == g::RtuParse::kBadCrc) {
    ++stats_.crc_errors;
    return 0;
  }
  if (parsed != g::RtuParse::kOk || length != frame.size()) {
    ++stats_.malformed;
    return 0;
  }
  const bool broadcast = req.slave == 0;
  if (req.slave != id_ && !broadcast) {
    ++stats_.other_slave;
    return 0;
  }
  ++stats_.frames;
  auto reply_exception = [&](std::uint8_t code) -> std::size_t {
    ++stats_.exceptions;
    if (broadcast) return 0;
    return g::encode_exception(id_, req.function, static_cast<g::ModbusException>(code), response);
  };
  if (req.function == g::kFunctionReadHolding) {
    if (broadcast) return 0;  // reads are not broadcast
    if (req.count == 0 || req.count > g::kMaxReadCount) {
      return reply_exception(static_cast<std::uint8_t>(g::ModbusException::kIllegalDataValue));
    }
    std::array<std::uint16_t, core::runtime::kMaxRegisters> regs{};
    const std::uint8_t code = hande_.read_registers(req.address, req.count, regs, now_ns);
    if (code != 0) return reply_exception(code);
    return g::encode_read_response(id_, std::span(regs).first(req.count), response);
  }
  if (req.function == g::kFunctionWriteMultiple) {
    if (req.count == 0 || req.count > g::kMaxWriteCount) {
      return reply_exception(static_cast<std::uint8_t>(g::ModbusException::kIllegalDataValue));
    }
    if (req.count > req.values.size()) {
      return reply_exception(static_cast<std::uint8_t>(g::ModbusException::kIllegalDataAddress));
    }
    const std::uint8_t code =
        hande_.write_registers(req.address, std::span(req.values).first(req.count), now_ns);
    if (code != 0) return reply_exception(code);
    if (broadcast) return 0;
    return g::encode_write_response(id_, req.address, req.count, response);
  }
  return reply_exception(static_cast<std::uint8_t>(g::ModbusException::kIllegalFunction));
}

}  // namespace labmm::drivers::sim
