#include "labmm/drivers/ur/dashboard_client.hpp"

#include <algorithm>

namespace labmm::drivers::ur {

using core::runtime::IoStatus;
using core::runtime::OpenStatus;

void DashboardClient::start() {
  close();
  started_ = true;
}

void DashboardClient::close() {
  stream_.close();
  tx_.clear();
  line_len_ = 0;
  started_ = connected_ = failed_ = greeted_ = waiting_ = false;
}

bool DashboardClient::send(std::string_view command) {
  if (!ready() || command.size() + 1 > 512) {
    return false;
  }
  tx_.append(as_bytes(command));
  tx_.append(as_bytes("\n"));
  waiting_ = true;
  return true;
}

void DashboardClient::step(std::int64_t) {
  if (!started_ || failed_) {
    return;
  }
  if (!connected_) {
    const auto st = stream_.open_step();
    if (st == OpenStatus::kInProgress) {
      return;
    }
    if (st != OpenStatus::kConnected) {
      failed_ = true;
      return;
    }
    connected_ = true;
  }
  std::array<std::byte, 512> buf{};
  while (true) {
    const auto r = stream_.read_some(buf);
    if (r.status == IoStatus::kWouldBlock) {
      break;
    }
    if (r.status != IoStatus::kOk) {
      failed_ = true;
      stream_.close();
      connected_ = false;
      return;
    }
    for (std::size_t i = 0; i < r.bytes; ++i) {
      const char c = static_cast<char>(buf[i]);
      if (c == '\n') {
        reply_len_ = line_len_;
        std::copy_n(line_.begin(), line_len_, reply_.begin());
        line_len_ = 0;
        if (!greeted_) {
          greeted_ = true;
        } else {
          waiting_ = false;
          ++replies_;
        }
      } else if (line_len_ < line_.size()) {
        line_[line_len_++] = c;
      }
    }
  }
  if (tx_.flush(stream_) != IoStatus::kOk) {
    failed_ = true;
    stream_.close();
    connected_ = false;
  }
}

}  // namespace labmm::drivers::ur
