#pragma once
// Cuts a received byte stream into RTU request frames. Functions 3 and 16 carry their length, so
// their frames are delivered as soon as they are complete; anything else ends at the
// inter-frame silence (3.5 characters on a real line; longer over a pty, whose bytes come in
// scheduler-sized bursts). A burst that overflows the RTU limit is dropped and counted.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "labmm/drivers/gripper/rtu_codec.hpp"

namespace labmm::drivers::sim {

class RtuFrameAssembler {
 public:
  explicit RtuFrameAssembler(std::int64_t gap_ns) : gap_ns_(gap_ns) {}

  void push(std::span<const std::uint8_t> bytes, std::int64_t now_ns);
  // Copies the next complete frame into `out` (kRtuMaxFrame bytes) and returns its length, or 0.
  std::size_t pop(std::int64_t now_ns, std::span<std::uint8_t> out);

  std::size_t buffered() const { return size_; }
  std::uint32_t overruns() const { return overruns_; }

 private:
  std::size_t take(std::size_t n, std::span<std::uint8_t> out);

  std::int64_t gap_ns_;
  std::array<std::uint8_t, gripper::kRtuMaxFrame> buf_{};
  std::size_t size_ = 0;
  std::int64_t last_byte_ns_ = 0;
  std::uint32_t overruns_ = 0;
};

}  // namespace labmm::drivers::sim
