#pragma once
// A connected, non-blocking, ordered byte stream: a TCP socket on the robot, an in-memory pipe
// in simulation. Protocol code (UR, Modbus) is written against this, so the bytes the simulation
// tests are the bytes the robot sees.
#include <cstddef>
#include <cstdint>
#include <span>

namespace labmm::core::runtime {

enum class IoStatus : std::uint8_t {
  kOk,          // bytes > 0 were moved
  kWouldBlock,  // nothing to read / no room to write now; try again next cycle
  kClosed,      // the peer ended the stream (closed or reset it): nothing more will come
  kError,       // the stream failed; reopen it
};

struct IoResult {
  std::size_t bytes = 0;
  IoStatus status = IoStatus::kOk;
};

class ByteStream {
 public:
  virtual ~ByteStream() = default;
  // Reads at most out.size() bytes without blocking.
  virtual IoResult read_some(std::span<std::byte> out) = 0;
  // Writes at most in.size() bytes without blocking; a short write is normal.
  virtual IoResult write_some(std::span<const std::byte> in) = 0;
  virtual bool is_open() const = 0;
  virtual void close() = 0;
};

}  // namespace labmm::core::runtime
