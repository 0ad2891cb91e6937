#pragma once
// A register port: one Modbus-style exchange at a time (read or write holding registers), started
// and completed without blocking. On the robot it is libmodbus RTU on a serial device, its
// exchanges on an I/O thread (drivers/gripper); in simulation it is the simulated device's
// registers answered in-process (drivers/sim). Device logic above it (the Hand-E's activation,
// moves, status and fault decoding) is the same code in both.
//
// Time comes in as an argument so a port that steps a byte stream itself can apply its own
// deadlines deterministically; a port with an I/O thread applies the transport's timeout there.
#include <array>
#include <cstdint>

namespace labmm::core::runtime {

// Enough for any device on the arm's tool bus (the Hand-E uses 3 registers each way).
inline constexpr std::uint16_t kMaxRegisters = 16;

enum class RegisterOp : std::uint8_t {
  kReadHolding,    // Modbus function code 3
  kWriteMultiple,  // Modbus function code 16
};

struct RegisterRequest {
  RegisterOp op = RegisterOp::kReadHolding;
  std::uint16_t address = 0;
  std::uint16_t count = 0;                            // 1..kMaxRegisters
  std::array<std::uint16_t, kMaxRegisters> values{};  // for writes
};

enum class RegisterStatus : std::uint8_t {
  kOk,           // the device answered; values hold the registers read
  kTimeout,      // no (complete) answer within the response timeout
  kCrcError,     // an answer arrived with a bad CRC (a corrupted frame)
  kException,    // the device answered with a Modbus exception (exception_code)
  kBadResponse,  // an answer that does not match the request (slave, function, length)
  kIoError,      // the transport failed (device unplugged, port closed)
};

struct RegisterReply {
  RegisterStatus status = RegisterStatus::kOk;
  std::uint8_t exception_code = 0;  // Modbus exception code when status == kException
  std::uint16_t count = 0;          // registers in values (reads)
  std::array<std::uint16_t, kMaxRegisters> values{};
};

class RegisterPort {
 public:
  virtual ~RegisterPort() = default;
  // Starts one exchange. Returns false (and does nothing) while another exchange is in flight or
  // the request is invalid (count 0 or above kMaxRegisters). Never blocks.
  virtual bool try_start(const RegisterRequest& request, std::int64_t now_ns) = 0;
  // Returns true once the exchange in flight has finished, with its reply; the port is then free.
  // Returns false while it is still in flight or when none was started. Never blocks.
  virtual bool try_complete(RegisterReply& reply, std::int64_t now_ns) = 0;
  // True while an exchange is in flight (started and not yet collected by try_complete).
  virtual bool busy() const = 0;
};

}  // namespace labmm::core::runtime
