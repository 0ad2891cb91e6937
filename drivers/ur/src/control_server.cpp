#include "labmm/drivers/ur/control_server.hpp"

#include "labmm/drivers/ur/control_codec.hpp"

namespace labmm::drivers::ur {

using core::runtime::IoStatus;
using core::runtime::OpenStatus;

void ControlServer::drop() {
  stream_.close();
  tx_.clear();
  rlen_ = 0;
  connected_ = false;
}

bool ControlServer::write(std::span<const std::byte> message) {
  return connected_ && tx_.append(message);
}

bool ControlServer::pop_result(std::int32_t& result) {
  if (rcount_ == 0) {
    return false;
  }
  result = results_[rhead_];
  rhead_ = (rhead_ + 1) % results_.size();
  --rcount_;
  return true;
}

bool ControlServer::step() {
  if (stream_.open_step() != OpenStatus::kConnected) {
    connected_ = false;
    return false;
  }
  if (!connected_) {
    connected_ = true;
    ++connections_;
    tx_.clear();
    rlen_ = 0;
  }
  // Bounded: a peer sending without pause cannot hold the arm task's cycle (results are a few
  // per trajectory; what is left waits for the next step).
  for (int i = 0; i < kReadsPerStep; ++i) {
    const auto r = stream_.read_some(std::span<std::byte>(rbuf_).subspan(rlen_));
    if (r.status == IoStatus::kWouldBlock) {
      break;
    }
    if (r.status != IoStatus::kOk) {
      drop();
      return false;
    }
    rlen_ += r.bytes;
    if (rlen_ == rbuf_.size()) {
      rlen_ = 0;
      if (const auto v = control::parse_result(rbuf_); v && rcount_ < results_.size()) {
        results_[(rhead_ + rcount_) % results_.size()] = *v;
        ++rcount_;
      }
    }
  }
  if (tx_.flush(stream_) != IoStatus::kOk) {
    drop();
    return false;
  }
  return true;
}

}  // namespace labmm::drivers::ur
