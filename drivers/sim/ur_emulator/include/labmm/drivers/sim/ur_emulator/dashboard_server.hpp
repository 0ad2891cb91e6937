#pragma once
// The dashboard server (29999): greeting line on connect, one reply line per command line,
// `quit` answers "Disconnected" and closes. What a command does is the handler's business.
#include <array>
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
  DashboardServer(core::runtime::ConnectableStream& stream, DashboardHandler& handler)
      : stream_(stream), handler_(handler) {}
  void step();
  bool connected() const { return connected_; }

 private:
  core::runtime::ConnectableStream& stream_;
  DashboardHandler& handler_;
  ur::TxBuffer tx_{1 << 14};
  std::array<std::byte, 1024> rx_{};
  std::string line_;
  bool connected_ = false;
  bool quitting_ = false;
};

}  // namespace labmm::drivers::sim
