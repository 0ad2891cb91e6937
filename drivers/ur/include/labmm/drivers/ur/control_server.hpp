#pragma once
// One PC-side server the URScript connects to (reverse 50001, trajectory 50003, script command
// 50004): accepts a single client (the stream refuses a second one), queues whole messages for
// it, and collects the int32 results it sends back (trajectory / tool-contact results).
#include <array>
#include <cstdint>
#include <span>

#include "labmm/core/runtime/hal/connectable_stream.hpp"
#include "labmm/drivers/ur/stream_buffer.hpp"

namespace labmm::drivers::ur {

class ControlServer {
 public:
  static constexpr int kReadsPerStep = 16;

  explicit ControlServer(core::runtime::ConnectableStream& stream, std::size_t tx_capacity = 4096)
      : stream_(stream), tx_(tx_capacity) {}
  // Accepts, reads results, flushes. Returns true while a client is connected.
  bool step();
  void drop();  // closes the client connection (the server keeps listening)
  bool connected() const { return connected_; }
  // Queues one whole message; false (nothing queued) if not connected or no room.
  bool write(std::span<const std::byte> message);
  // The next result the client sent, if any.
  bool pop_result(std::int32_t& result);
  std::uint64_t connections() const { return connections_; }

 private:
  core::runtime::ConnectableStream& stream_;
  TxBuffer tx_;
  std::array<std::byte, 4> rbuf_{};
  std::size_t rlen_ = 0;
  std::array<std::int32_t, 16> results_{};
  std::size_t rhead_ = 0;
  std::size_t rcount_ = 0;
  bool connected_ = false;
  std::uint64_t connections_ = 0;
};

}  // namespace labmm::drivers::ur
