#include "labmm/drivers/sim/ur_emulator/dashboard_server.hpp"

namespace labmm::drivers::sim {

using core::runtime::IoStatus;
using core::runtime::OpenStatus;

void DashboardServer::step() {
  if (stream_.open_step() != OpenStatus::kConnected) {
    connected_ = false;
    return;
  }
  if (!connected_) {
    connected_ = true;
    quitting_ = false;
    line_.clear();
    tx_.clear();
    tx_.append(ur::as_bytes("Connected: Universal Robots Dashboard Server\n"));
  }
  while (!quitting_) {
    const auto r = stream_.read_some(rx_);
    if (r.status == IoStatus::kWouldBlock) {
      break;
    }
    if (r.status != IoStatus::kOk) {
      stream_.close();
      connected_ = false;
      return;
    }
    for (std::size_t i = 0; i < r.bytes; ++i) {
      const char c = static_cast<char>(rx_[i]);
      if (c != '\n') {
        if (c != '\r' && line_.size() < 4096) {
          line_ += c;
        }
        continue;
      }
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
      if (quitting_) {
        break;
      }
    }
  }
  if (tx_.flush(stream_) != IoStatus::kOk || (quitting_ && tx_.pending() == 0)) {
    stream_.close();
    connected_ = false;
  }
}

}  // namespace labmm::drivers::sim
