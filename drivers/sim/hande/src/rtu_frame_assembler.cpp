#include "labmm/drivers/sim/hande/rtu_frame_assembler.hpp"

#include <algorithm>
#include <cstring>

namespace labmm::drivers::sim {

void RtuFrameAssembler::push(std::span<const std::uint8_t> bytes, std::int64_t now_ns) {
  if (bytes.empty()) return;
  // Bytes after a silence start a new frame: what was left over is stale.
  if (size_ > 0 && now_ns - last_byte_ns_ >= gap_ns_) size_ = 0;
  for (const std::uint8_t b : bytes) {
    if (size_ == buf_.size()) {
      ++overruns_;
      size_ = 0;
    }
    buf_[size_++] = b;
  }
  last_byte_ns_ = now_ns;
}

std::size_t RtuFrameAssembler::take(std::size_t n, std::span<std::uint8_t> out) {
  n = std::min({n, size_, out.size()});
  std::memcpy(out.data(), buf_.data(), n);
  std::memmove(buf_.data(), buf_.data() + n, size_ - n);
  size_ -= n;
  return n;
}

std::size_t RtuFrameAssembler::pop(std::int64_t now_ns, std::span<std::uint8_t> out) {
  if (size_ == 0) return 0;
  const std::span<const std::uint8_t> pending(buf_.data(), size_);
  const std::size_t need = gripper::rtu_request_length(pending);
  if (need > 0 && size_ >= need) return take(need, out);
  if (now_ns - last_byte_ns_ >= gap_ns_) return take(size_, out);  // the silence ends it
  return 0;
}

}  // namespace labmm::drivers::sim
