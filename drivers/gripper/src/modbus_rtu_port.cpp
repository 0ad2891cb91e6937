#include "labmm/drivers/gripper/modbus_rtu_port.hpp"

#include <modbus/modbus.h>

#include <cerrno>

namespace labmm::drivers::gripper {

namespace rt = core::runtime;

std::unique_ptr<ModbusRtuPort> ModbusRtuPort::open(const HandeConfig& config, std::string& error) {
  modbus_t* ctx = modbus_new_rtu(config.device.c_str(), config.baud, 'N', 8, 1);
  if (ctx == nullptr) {
    error =
        "cannot create a Modbus RTU context for " + config.device + ": " + modbus_strerror(errno);
    return nullptr;
  }
  const auto timeout_us = static_cast<std::uint32_t>(config.response_timeout_ns / 1000);
  if (modbus_set_slave(ctx, config.slave_id) != 0 ||
      modbus_set_response_timeout(ctx, timeout_us / 1'000'000, timeout_us % 1'000'000) != 0 ||
      // Between two bytes of one answer: far below the response timeout at 115200 baud.
      modbus_set_byte_timeout(ctx, 0, 20'000) != 0) {
    error = std::string("cannot configure the Modbus context: ") + modbus_strerror(errno);
    modbus_free(ctx);
    return nullptr;
  }
  if (modbus_connect(ctx) != 0) {
    error = "cannot open " + config.device + ": " + modbus_strerror(errno);
    modbus_free(ctx);
    return nullptr;
  }
  return std::unique_ptr<ModbusRtuPort>(new ModbusRtuPort(ctx));
}

ModbusRtuPort::ModbusRtuPort(_modbus* ctx) : ctx_(ctx) {
  io_ = std::thread([this] { run(); });
}

ModbusRtuPort::~ModbusRtuPort() {
  // Let an exchange in flight finish (bounded by the response timeout), then stop the thread.
  for (std::uint32_t s = state_.load(std::memory_order_acquire); s == kRequested;
       s = state_.load(std::memory_order_acquire)) {
    state_.wait(s, std::memory_order_acquire);
  }
  state_.store(kStop, std::memory_order_release);
  state_.notify_all();
  io_.join();
  modbus_close(ctx_);
  modbus_free(ctx_);
}

bool ModbusRtuPort::try_start(const rt::RegisterRequest& request, std::int64_t /*now_ns*/) {
  if (request.count == 0 || request.count > rt::kMaxRegisters) return false;
  if (state_.load(std::memory_order_acquire) != kIdle) return false;
  request_ = request;
  state_.store(kRequested, std::memory_order_release);
  state_.notify_one();  // a futex wake: does not block
  return true;
}

bool ModbusRtuPort::try_complete(rt::RegisterReply& reply, std::int64_t /*now_ns*/) {
  if (state_.load(std::memory_order_acquire) != kDone) return false;
  reply = reply_;
  state_.store(kIdle, std::memory_order_release);
  return true;
}

bool ModbusRtuPort::busy() const {
  const std::uint32_t s = state_.load(std::memory_order_acquire);
  return s == kRequested || s == kDone;
}

void ModbusRtuPort::run() {
  for (;;) {
    std::uint32_t s = state_.load(std::memory_order_acquire);
    if (s == kStop) return;
    if (s != kRequested) {
      state_.wait(s, std::memory_order_acquire);
      continue;
    }
    exchange();
    state_.store(kDone, std::memory_order_release);
    state_.notify_all();  // the destructor may be waiting for the exchange to end
  }
}

void ModbusRtuPort::exchange() {
  if (reconnect_before_next_) {
    // The device failed (a USB adapter unplugged and back, a bridge restarted): reopen it, once
    // per exchange, so a lasting failure costs one open() per poll and nothing more.
    modbus_close(ctx_);
    if (modbus_connect(ctx_) != 0) {
      reply_ = rt::RegisterReply{};
      reply_.status = rt::RegisterStatus::kIoError;
      return;
    }
    reconnect_before_next_ = false;
    flush_before_next_ = false;
  }
  if (flush_before_next_) {
    modbus_flush(ctx_);  // a late answer to the previous request must not be taken for this one
    flush_before_next_ = false;
  }
  reply_ = rt::RegisterReply{};
  int rc = -1;
  if (request_.op == rt::RegisterOp::kReadHolding) {
    rc = modbus_read_registers(ctx_, request_.address, request_.count, reply_.values.data());
    if (rc >= 0) reply_.count = static_cast<std::uint16_t>(rc);
  } else {
    rc = modbus_write_registers(ctx_, request_.address, request_.count, request_.values.data());
  }
  if (rc >= 0) {
    reply_.status = rt::RegisterStatus::kOk;
    return;
  }
  const int err = errno;
  flush_before_next_ = true;
  if (err == ETIMEDOUT) {
    reply_.status = rt::RegisterStatus::kTimeout;
  } else if (err == EMBBADCRC) {
    reply_.status = rt::RegisterStatus::kCrcError;
  } else if (err > MODBUS_ENOBASE && err <= EMBXGTAR) {
    reply_.status = rt::RegisterStatus::kException;
    reply_.exception_code = static_cast<std::uint8_t>(err - MODBUS_ENOBASE);
    flush_before_next_ = false;
  } else if (err == EMBBADDATA || err == EMBBADEXC || err == EMBUNKEXC || err == EMBMDATA ||
             err == EMBBADSLAVE) {
    reply_.status = rt::RegisterStatus::kBadResponse;
  } else {
    reply_.status = rt::RegisterStatus::kIoError;
    reconnect_before_next_ = true;
  }
}

}  // namespace labmm::drivers::gripper
