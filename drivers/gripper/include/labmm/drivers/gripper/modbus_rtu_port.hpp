#pragma once
// The robot's RegisterPort: Debian's libmodbus, RTU on a serial device (115200 8N1 by default).
// libmodbus blocks for up to the response timeout, so its context is owned by an I/O thread;
// the cyclic task and that thread share one request/reply slot through an atomic state word
// (single producer, single consumer, one exchange in flight), so try_start / try_complete never
// lock, allocate or block. The I/O thread sleeps on the state word (std::atomic::wait) and the
// task wakes it with notify_one.
//
// The runtime's Ring<T,N> is not needed here: the Hand-E protocol has at most one exchange in
// flight, so a one-deep slot is the whole queue.
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>

#include "labmm/core/runtime/hal/register_port.hpp"
#include "labmm/drivers/gripper/hande_config.hpp"

struct _modbus;  // libmodbus's context (modbus_t), kept out of this header

namespace labmm::drivers::gripper {

class ModbusRtuPort final : public core::runtime::RegisterPort {
 public:
  // Opens `config.device` (baud, 8N1, slave id, response timeout from config) and starts the I/O
  // thread. Returns nullptr with a message in `error` when the device cannot be opened.
  static std::unique_ptr<ModbusRtuPort> open(const HandeConfig& config, std::string& error);
  ~ModbusRtuPort() override;
  ModbusRtuPort(const ModbusRtuPort&) = delete;
  ModbusRtuPort& operator=(const ModbusRtuPort&) = delete;

  bool try_start(const core::runtime::RegisterRequest& request, std::int64_t now_ns) override;
  bool try_complete(core::runtime::RegisterReply& reply, std::int64_t now_ns) override;
  bool busy() const override;

 private:
  enum State : std::uint32_t { kIdle, kRequested, kDone, kStop };

  explicit ModbusRtuPort(_modbus* ctx);
  void run();
  void exchange();

  _modbus* ctx_;
  std::atomic<std::uint32_t> state_{kIdle};
  // Written by the task while state_ is kIdle, read by the I/O thread while kRequested.
  core::runtime::RegisterRequest request_{};
  // Written by the I/O thread while kRequested, read by the task once kDone.
  core::runtime::RegisterReply reply_{};
  bool flush_before_next_ = false;      // I/O thread only: drop stale bytes after an error
  bool reconnect_before_next_ = false;  // I/O thread only: reopen the device after an I/O error
  std::thread io_;
};

}  // namespace labmm::drivers::gripper
