#include "labmm/drivers/sim/hande/sim_register_port.hpp"

#include <span>

namespace labmm::drivers::sim {

namespace g = gripper;
namespace rt = core::runtime;

bool SimRegisterPort::try_start(const rt::RegisterRequest& request, std::int64_t /*now_ns*/) {
  if (pending_ || request.count == 0 || request.count > rt::kMaxRegisters) return false;
  if (request.op == rt::RegisterOp::kReadHolding) {
    function_ = g::kFunctionReadHolding;
    request_size_ =
        g::encode_read_request(slave_.slave_id(), request.address, request.count, request_);
  } else {
    function_ = g::kFunctionWriteMultiple;
    request_size_ =
        g::encode_write_request(slave_.slave_id(), request.address,
                                std::span(request.values).first(request.count), request_);
  }
  pending_ = request_size_ > 0;
  return pending_;
}

bool SimRegisterPort::try_complete(rt::RegisterReply& reply, std::int64_t now_ns) {
  if (!pending_) return false;
  pending_ = false;
  ++exchanges_;
  reply = rt::RegisterReply{};
  std::array<std::uint8_t, g::kRtuMaxFrame> response{};
  const std::size_t n = slave_.handle(std::span(request_.data(), request_size_), now_ns, response);
  if (n == 0 || drop_next_ > 0) {
    if (drop_next_ > 0) --drop_next_;
    reply.status = rt::RegisterStatus::kTimeout;
    return true;
  }
  if (corrupt_next_ > 0) {
    --corrupt_next_;
    response[n / 2] ^= 0x10;
  }
  g::RtuFrame frame;
  std::size_t length = 0;
  const g::RtuParse parsed =
      g::parse_rtu_response(std::span(response.data(), n), function_, frame, length);
  if (parsed == g::RtuParse::kBadCrc) {
    reply.status = rt::RegisterStatus::kCrcError;
  } else if (parsed != g::RtuParse::kOk || length != n || frame.slave != slave_.slave_id()) {
    reply.status = rt::RegisterStatus::kBadResponse;
  } else if ((frame.function & g::kExceptionFlag) != 0) {
    reply.status = rt::RegisterStatus::kException;
    reply.exception_code = frame.exception_code;
  } else {
    reply.status = rt::RegisterStatus::kOk;
    reply.count = frame.count;
    reply.values = frame.values;
  }
  return true;
}

}  // namespace labmm::drivers::sim
