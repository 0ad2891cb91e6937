#pragma once
// Fixed-capacity receive and transmit buffers between a ByteStream and a framed protocol. The
// receive side accumulates partial frames across reads (TCP segments split and merge frames);
// the transmit side keeps what a short non-blocking write left over for the next step. Storage
// is allocated once at construction.
#include <algorithm>
#include <cstddef>
#include <cstring>
#include <span>
#include <string_view>
#include <vector>

#include "labmm/core/runtime/hal/byte_stream.hpp"

namespace labmm::drivers::ur {

class RxBuffer {
 public:
  explicit RxBuffer(std::size_t capacity) : buf_(capacity) {}
  // Reads what the stream has, up to the free space. kOk if anything arrived or nothing is
  // pending; kClosed / kError when the stream ended.
  core::runtime::IoStatus fill(core::runtime::ByteStream& s) {
    compact();
    for (int i = 0; i < 8 && len_ < buf_.size(); ++i) {
      const auto r = s.read_some(std::span<std::byte>(buf_).subspan(len_));
      if (r.status == core::runtime::IoStatus::kOk) {
        len_ += r.bytes;
        continue;
      }
      if (r.status == core::runtime::IoStatus::kWouldBlock) {
        break;
      }
      return r.status;
    }
    return core::runtime::IoStatus::kOk;
  }
  std::span<const std::byte> data() const {
    return std::span<const std::byte>(buf_).subspan(start_, len_ - start_);
  }
  void consume(std::size_t n) { start_ += std::min(n, len_ - start_); }
  bool full() const { return start_ == 0 && len_ == buf_.size(); }
  void clear() { start_ = len_ = 0; }
  // Appends bytes directly (tests, in-process feeds).
  bool push(std::span<const std::byte> in) {
    compact();
    if (in.size() > buf_.size() - len_) {
      return false;
    }
    std::memcpy(buf_.data() + len_, in.data(), in.size());
    len_ += in.size();
    return true;
  }

 private:
  void compact() {
    if (start_ == 0) {
      return;
    }
    std::memmove(buf_.data(), buf_.data() + start_, len_ - start_);
    len_ -= start_;
    start_ = 0;
  }
  std::vector<std::byte> buf_;
  std::size_t start_ = 0;
  std::size_t len_ = 0;
};

class TxBuffer {
 public:
  explicit TxBuffer(std::size_t capacity) : buf_(capacity) {}
  // Queues a whole message; false (nothing queued) if it does not fit.
  bool append(std::span<const std::byte> in) {
    if (start_ > 0 && in.size() > buf_.size() - len_) {
      std::memmove(buf_.data(), buf_.data() + start_, len_ - start_);
      len_ -= start_;
      start_ = 0;
    }
    if (in.size() > buf_.size() - len_) {
      return false;
    }
    std::memcpy(buf_.data() + len_, in.data(), in.size());
    len_ += in.size();
    return true;
  }
  // Free space for a message written in place; commit(n) queues it.
  std::span<std::byte> space() {
    if (start_ > 0) {
      std::memmove(buf_.data(), buf_.data() + start_, len_ - start_);
      len_ -= start_;
      start_ = 0;
    }
    return std::span<std::byte>(buf_).subspan(len_);
  }
  void commit(std::size_t n) { len_ += n; }
  // Writes what the stream takes now. kOk unless the stream failed.
  core::runtime::IoStatus flush(core::runtime::ByteStream& s) {
    while (start_ < len_) {
      const auto r = s.write_some(std::span<const std::byte>(buf_).subspan(start_, len_ - start_));
      if (r.status == core::runtime::IoStatus::kOk) {
        start_ += r.bytes;
        continue;
      }
      if (r.status == core::runtime::IoStatus::kWouldBlock) {
        return core::runtime::IoStatus::kOk;
      }
      return r.status;
    }
    start_ = len_ = 0;
    return core::runtime::IoStatus::kOk;
  }
  std::size_t pending() const { return len_ - start_; }
  // Bytes a message may have and still be queued (after the compaction append() does).
  std::size_t room() const { return buf_.size() - pending(); }
  void clear() { start_ = len_ = 0; }

 private:
  std::vector<std::byte> buf_;
  std::size_t start_ = 0;
  std::size_t len_ = 0;
};

inline std::span<const std::byte> as_bytes(std::string_view s) {
  return {reinterpret_cast<const std::byte*>(s.data()), s.size()};
}

}  // namespace labmm::drivers::ur
