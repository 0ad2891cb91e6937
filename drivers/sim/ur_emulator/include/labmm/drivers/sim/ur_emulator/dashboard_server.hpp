#pragma once
// One dashboard session (29999): greeting line on connect, one reply line per command line,
// `quit` answers "Disconnected" and closes. What a command does is the handler's business.
// Bounded work per controller cycle: at most kReadBytesPerCycle read and kLinesPerCycle
// commands answered, and a command is taken only when its reply fits the reply buffer, so a
// flood of lines is slowed down by TCP (the unread bytes stay in the socket) instead of holding
// the cycle, and no reply is ever dropped. idle_cycles() counts the cycles since the client sent
// or took a byte.
#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include "labmm/core/runtime/hal/connectable_stream.hpp"
#include "labmm/drivers/ur/stream_buffer.hpp"

namespace labmm::drivers::sim {

class DashboardHandler {
 public:
  virtual ~DashboardHandler() = default;
  virtual std::string on_dashboard(std::string_view command) = 0;
};

class DashboardServer {
 public:
  static constexpr std::size_t kReadBytesPerCycle = 4096;
  static constexpr int kLinesPerCycle = 32;
  static constexpr std::size_t kMaxLineBytes = 4096;

  DashboardServer(core::runtime::ConnectableStream& stream, DashboardHandler& handler)
      : stream_(stream), handler_(handler) {}
  // One cycle; a free session takes a new client only if may_accept.
  void step(bool may_accept = true);
  bool connected() const { return connected_; }
  // Cycles since the client last sent a byte or took one.
  std::uint64_t idle_cycles() const { return idle_; }
  // Ends the session (the slot takes a new client afterwards).
  void close();

 private:
  core::runtime::ConnectableStream& stream_;
  DashboardHandler& handler_;
  ur::TxBuffer tx_{1 << 14};
  std::array<std::byte, kReadBytesPerCycle> rx_{};
  std::size_t rx_len_ = 0;  // bytes in rx_ not yet handled
  std::size_t rx_pos_ = 0;
  std::string line_;
  bool connected_ = false;
  bool quitting_ = false;
  std::uint64_t idle_ = 0;
};

}  // namespace labmm::drivers::sim
