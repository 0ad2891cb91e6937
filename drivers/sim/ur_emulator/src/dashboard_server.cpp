#include "labmm/drivers/sim/ur_emulator/dashboard_server.hpp"

namespace labmm::drivers::sim {

using core::runtime::IoStatus;
using core::runtime::OpenStatus;

namespace {
// The longest reply: "could not understand: '<line>'" with a line of kMaxLineBytes.
constexpr std::size_t kMaxReplyBytes = DashboardServer::kMaxLineBytes + 64;
}  // namespace

void DashboardServer::close() {
  stream_.close();
  connected_ = false;
}

void DashboardServer::step(bool may_accept) {
  if ((!connected_ && !may_accept) || stream_.open_step() != OpenStatus::kConnected) {
    connected_ = false;
    return;
  }
  if (!connected_) {
    connected_ = true;
    quitting_ = false;
    line_.clear();
    tx_.clear();
    rx_len_ = rx_pos_ = 0;
    idle_ = 0;
    tx_.append(ur::as_bytes("Connected: Universal Robots Dashboard Server\n"));
  }
  bool active = false;
  if (rx_pos_ == rx_len_ && !quitting_) {
    // Reads only once the previous bytes are handled: the rest waits in the socket.
    rx_pos_ = rx_len_ = 0;
    const auto r = stream_.read_some(rx_);
    if (r.status == IoStatus::kOk) {
      rx_len_ = r.bytes;
      active = true;
    } else if (r.status != IoStatus::kWouldBlock) {
      close();
      return;
    }
  }
  for (int lines = 0; rx_pos_ < rx_len_ && !quitting_ && lines < kLinesPerCycle;) {
    const char c = static_cast<char>(rx_[rx_pos_]);
    if (c != '\n') {
      if (c != '\r' && line_.size() < kMaxLineBytes) {
        line_ += c;
      }
      ++rx_pos_;
      continue;
    }
    if (tx_.room() < kMaxReplyBytes) {
      break;  // the client is not reading its replies: take the command next cycle
    }
    ++rx_pos_;
    ++lines;
    std::string reply;
    if (line_ == "quit") {
      reply = "Disconnected";
      quitting_ = true;
    } else {
      reply = handler_.on_dashboard(line_);
    }
    reply += '\n';
    tx_.append(ur::as_bytes(reply));
    line_.clear();
  }
  const std::size_t before = tx_.pending();
  if (tx_.flush(stream_) != IoStatus::kOk || (quitting_ && tx_.pending() == 0)) {
    close();
    return;
  }
  active = active || tx_.pending() < before;
  idle_ = active ? 0 : idle_ + 1;
}

}  // namespace labmm::drivers::sim
