#include "labmm/drivers/sim/hande/hande_stream_server.hpp"

#include <cstring>
#include <span>

namespace labmm::drivers::sim {

namespace rt = core::runtime;

HandeStreamServer::HandeStreamServer(rt::ByteStream& stream, HandeRtuSlave& slave,
                                     std::int64_t gap_ns)
    : stream_(stream), slave_(slave), assembler_(gap_ns) {}

void HandeStreamServer::flush_tx() {
  while (tx_size_ > 0) {
    const rt::IoResult w = stream_.write_some(std::as_bytes(std::span(tx_.data(), tx_size_)));
    if (w.status != rt::IoStatus::kOk || w.bytes == 0) {
      if (w.status != rt::IoStatus::kWouldBlock) tx_size_ = 0;  // the stream failed
      return;
    }
    std::memmove(tx_.data(), tx_.data() + w.bytes, tx_size_ - w.bytes);
    tx_size_ -= w.bytes;
  }
}

void HandeStreamServer::poll(std::int64_t now_ns) {
  flush_tx();
  for (;;) {
    const rt::IoResult r = stream_.read_some(std::as_writable_bytes(std::span(rx_)));
    if (r.status != rt::IoStatus::kOk || r.bytes == 0) break;
    assembler_.push(std::span(rx_.data(), r.bytes), now_ns);
  }
  for (std::size_t n = assembler_.pop(now_ns, frame_); n > 0; n = assembler_.pop(now_ns, frame_)) {
    if (silent_ && !apply_when_silent_) continue;
    std::array<std::uint8_t, gripper::kRtuMaxFrame> response{};
    const std::size_t len = slave_.handle(std::span(frame_.data(), n), now_ns, response);
    if (len == 0) continue;
    if (silent_) {
      ++stats_.swallowed;
      continue;
    }
    if (corrupt_next_ > 0) {
      --corrupt_next_;
      response[len / 2] ^= 0x10;  // a data byte, not a length byte: the master reads it whole
      ++stats_.corrupted;
    }
    if (tx_size_ + len > tx_.size()) tx_size_ = 0;  // a master that does not read: drop
    std::memcpy(tx_.data() + tx_size_, response.data(), len);
    tx_size_ += len;
    ++stats_.responses;
    flush_tx();
  }
}

}  // namespace labmm::drivers::sim
