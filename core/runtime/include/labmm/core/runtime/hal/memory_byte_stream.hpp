#pragma once
// An in-memory, connection-oriented byte pipe: the simulation's stand-in for one TCP port.
// A MemoryChannel has a server end and a client end, each a ConnectableStream. The server end
// "listens" once open_step() is called on it; the client end connects only while the server
// end listens (otherwise kRefused, as a closed TCP port). Closing either end tears down the
// connection: the peer reads what was already written, then kClosed. Buffers are allocated once
// at construction; no call allocates afterwards. Single-threaded: both ends are stepped by the
// same thread (the executive, a test), which makes simulation runs deterministic.
#include <cstddef>
#include <cstring>
#include <span>
#include <vector>

#include "labmm/core/runtime/hal/connectable_stream.hpp"

namespace labmm::core::runtime {

// A fixed-capacity byte ring.
class ByteRing {
 public:
  explicit ByteRing(std::size_t capacity) : buf_(capacity) {}
  std::size_t size() const { return size_; }
  std::size_t room() const { return buf_.size() - size_; }
  void clear() { head_ = size_ = 0; }
  std::size_t push(std::span<const std::byte> in) {
    const std::size_t n = in.size() < room() ? in.size() : room();
    for (std::size_t i = 0; i < n; ++i) {
      buf_[(head_ + size_ + i) % buf_.size()] = in[i];
    }
    size_ += n;
    return n;
  }
  std::size_t pop(std::span<std::byte> out) {
    const std::size_t n = out.size() < size_ ? out.size() : size_;
    for (std::size_t i = 0; i < n; ++i) {
      out[i] = buf_[(head_ + i) % buf_.size()];
    }
    head_ = (head_ + n) % buf_.size();
    size_ -= n;
    return n;
  }

 private:
  std::vector<std::byte> buf_;
  std::size_t head_ = 0;
  std::size_t size_ = 0;
};

class MemoryChannel {
 public:
  explicit MemoryChannel(std::size_t capacity = 1 << 16)
      : to_client_(capacity), to_server_(capacity), server_(*this, true), client_(*this, false) {}
  MemoryChannel(const MemoryChannel&) = delete;
  MemoryChannel& operator=(const MemoryChannel&) = delete;

  ConnectableStream& server() { return server_; }
  ConnectableStream& client() { return client_; }
  // Connections made so far (a reconnect test counts them).
  std::size_t connections() const { return connections_; }
  // Simulates the server host going away: stops listening and drops the connection.
  void shutdown_server() {
    listening_ = false;
    drop();
  }

 private:
  class End final : public ConnectableStream {
   public:
    End(MemoryChannel& ch, bool server) : ch_(ch), server_(server) {}
    IoResult read_some(std::span<std::byte> out) override {
      ByteRing& in = server_ ? ch_.to_server_ : ch_.to_client_;
      if (!open_) {
        return {0, IoStatus::kError};
      }
      if (in.size() == 0) {
        return {0, ch_.connected_ ? IoStatus::kWouldBlock : IoStatus::kClosed};
      }
      return {in.pop(out), IoStatus::kOk};
    }
    IoResult write_some(std::span<const std::byte> data) override {
      if (!open_ || !ch_.connected_) {
        return {0, open_ ? IoStatus::kClosed : IoStatus::kError};
      }
      ByteRing& out = server_ ? ch_.to_client_ : ch_.to_server_;
      const std::size_t n = out.push(data);
      return {n, n == 0 && !data.empty() ? IoStatus::kWouldBlock : IoStatus::kOk};
    }
    bool is_open() const override { return open_; }
    void close() override {
      if (open_) {
        open_ = false;
        ch_.connected_ = false;
      }
    }
    OpenStatus open_step() override {
      if (open_) {
        return OpenStatus::kConnected;
      }
      if (server_) {
        ch_.listening_ = true;
        // The client side connects (below) and opens this end when it does.
        return OpenStatus::kInProgress;
      }
      End& peer = ch_.server_;
      if (!ch_.listening_ || peer.open_) {
        return OpenStatus::kRefused;  // nobody listens, or the one client slot is taken
      }
      ch_.to_client_.clear();
      ch_.to_server_.clear();
      ch_.connected_ = true;
      ++ch_.connections_;
      open_ = true;
      peer.open_ = true;
      return OpenStatus::kConnected;
    }
    bool open_ = false;

   private:
    MemoryChannel& ch_;
    bool server_;
  };

  void drop() {
    connected_ = false;
    server_.open_ = false;
    client_.open_ = false;
  }

  ByteRing to_client_;
  ByteRing to_server_;
  End server_;
  End client_;
  bool listening_ = false;
  bool connected_ = false;
  std::size_t connections_ = 0;
};

}  // namespace labmm::core::runtime
