#pragma once
// Dashboard client (29999): reads the greeting, sends one command line at a time and keeps the
// reply line. Used for power on / brake release / unlock protective stop.
#include <array>
#include <cstdint>
#include <string_view>

#include "labmm/core/runtime/hal/connectable_stream.hpp"
#include "labmm/drivers/ur/stream_buffer.hpp"

namespace labmm::drivers::ur {

class DashboardClient {
 public:
  explicit DashboardClient(core::runtime::ConnectableStream& stream) : stream_(stream) {}
  void start();
  void close();
  void step(std::int64_t now_ns);

  bool ready() const { return greeted_ && !waiting_; }
  bool connected() const { return connected_; }
  bool failed() const { return failed_; }
  // Sends a command; false while another one awaits its reply.
  bool send(std::string_view command);
  // The last complete reply line, and how many replies have arrived.
  std::string_view last_reply() const { return {reply_.data(), reply_len_}; }
  std::uint64_t replies() const { return replies_; }

 private:
  core::runtime::ConnectableStream& stream_;
  TxBuffer tx_{512};
  std::array<char, 512> line_{};
  std::size_t line_len_ = 0;
  std::array<char, 512> reply_{};
  std::size_t reply_len_ = 0;
  std::uint64_t replies_ = 0;
  bool started_ = false;
  bool connected_ = false;
  bool failed_ = false;
  bool greeted_ = false;
  bool waiting_ = false;
};

}  // namespace labmm::drivers::ur
