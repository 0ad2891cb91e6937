#pragma once
// A pseudo-terminal pair: the slave side is a serial device path (/dev/pts/N) that serial code
// (libmodbus) opens as it would a USB-RS-485 adapter; the master side is this non-blocking
// ByteStream, where a simulated device reads the requests and writes its answers. Used by the
// gripper's pty tests and `labmm gripper --simulated`.
#include <memory>
#include <string>

#include "labmm/core/runtime/hal/byte_stream.hpp"

namespace labmm::drivers::linux {

class PtyPair final : public core::runtime::ByteStream {
 public:
  // Opens a pair with the slave in raw mode (no echo, no line discipline). nullptr and a message
  // in `error` on failure.
  static std::unique_ptr<PtyPair> open(std::string& error);
  ~PtyPair() override;
  PtyPair(const PtyPair&) = delete;
  PtyPair& operator=(const PtyPair&) = delete;

  // The device path of the slave side, for the serial code under test.
  const std::string& slave_path() const { return slave_path_; }

  core::runtime::IoResult read_some(std::span<std::byte> out) override;
  core::runtime::IoResult write_some(std::span<const std::byte> in) override;
  bool is_open() const override { return master_fd_ >= 0; }
  void close() override;

  // Waits up to timeout_ms for bytes on the master side; true when some are there.
  bool wait_readable(int timeout_ms) const;

 private:
  PtyPair(int master_fd, int slave_fd, std::string slave_path);

  int master_fd_;
  int slave_fd_;  // held open so the master never sees a hang-up while the client reopens
  std::string slave_path_;
};

}  // namespace labmm::drivers::linux
