#pragma once
// The simulated Hand-E on a byte stream (the master side of a pty, or an in-memory pipe): reads
// what has arrived, cuts it into frames, answers them. Non-blocking; call poll() often. Faults
// of the link are injected here: a gripper that stops answering, corrupted answers.
#include <array>
#include <cstddef>
#include <cstdint>

#include "labmm/core/runtime/hal/byte_stream.hpp"
#include "labmm/drivers/sim/hande/hande_rtu_slave.hpp"
#include "labmm/drivers/sim/hande/rtu_frame_assembler.hpp"

namespace labmm::drivers::sim {

struct StreamServerStats {
  std::uint32_t responses = 0;  // frames written back
  std::uint32_t corrupted = 0;  // of which corrupted on purpose
  std::uint32_t swallowed = 0;  // answers not sent because the server was silent
};

class HandeStreamServer {
 public:
  // gap_ns ends frames of unknown length (see RtuFrameAssembler).
  HandeStreamServer(core::runtime::ByteStream& stream, HandeRtuSlave& slave,
                    std::int64_t gap_ns = 2'000'000);

  void poll(std::int64_t now_ns);

  // The gripper stops answering (it still receives and applies writes when `apply` is true, as
  // one whose transmitter died; false: as one whose power is off).
  void set_silent(bool silent, bool apply = false) {
    silent_ = silent;
    apply_when_silent_ = apply;
  }
  // The next n answers get one bit flipped (their CRC then fails at the master).
  void corrupt_next(std::uint32_t n) { corrupt_next_ = n; }

  const StreamServerStats& stats() const { return stats_; }
  const RtuFrameAssembler& assembler() const { return assembler_; }

 private:
  void flush_tx();

  core::runtime::ByteStream& stream_;
  HandeRtuSlave& slave_;
  RtuFrameAssembler assembler_;
  bool silent_ = false;
  bool apply_when_silent_ = false;
  std::uint32_t corrupt_next_ = 0;
  std::array<std::uint8_t, gripper::kRtuMaxFrame> rx_{};
  std::array<std::uint8_t, gripper::kRtuMaxFrame> frame_{};
  std::array<std::uint8_t, gripper::kRtuMaxFrame> tx_{};
  std::size_t tx_size_ = 0;
  StreamServerStats stats_{};
};

}  // namespace labmm::drivers::sim
