#include "labmm/drivers/ur/primary_client.hpp"

namespace labmm::drivers::ur {

using core::runtime::IoStatus;
using core::runtime::OpenStatus;

namespace {
constexpr std::int64_t kVersionWaitNs = 2'000'000'000;
}

void PrimaryClient::start(std::int64_t now_ns) {
  close();
  started_ = true;
  failed_ = false;
  start_ns_ = now_ns;
}

void PrimaryClient::close() {
  stream_.close();
  rx_.clear();
  tx_.clear();
  started_ = connected_ = false;
  has_version_ = has_mode_ = has_config_ = has_kinematics_ = false;
}

bool PrimaryClient::send_script(std::string_view text) {
  if (!connected_ || text.size() + 1 > (1U << 17) - tx_.pending()) {
    return false;
  }
  return tx_.append(as_bytes(text)) && tx_.append(as_bytes("\n"));
}

void PrimaryClient::handle(const primary::FrameView& f) {
  if (f.type == primary::kRobotState) {
    primary::RobotState s;
    if (!primary::parse_robot_state(f.payload, s)) {
      return;  // a malformed state package is dropped, the stream stays in sync by length
    }
    if (s.has_mode) {
      mode_ = s.mode;
      has_mode_ = true;
    }
    if (s.has_config) {
      config_ = s.config;
      has_config_ = true;
    }
    if (s.has_kinematics) {
      kinematics_ = s.kinematics;
      has_kinematics_ = true;
    }
    return;
  }
  if (f.type != primary::kRobotMessage) {
    return;  // unknown types are skipped
  }
  const auto m = primary::parse_robot_message(f.payload);
  if (!m) {
    return;
  }
  if (m->type == primary::kVersion) {
    if (const auto v = primary::parse_version(m->body)) {
      major_ = v->major;
      minor_ = v->minor;
      has_version_ = true;
    }
  } else if (m->type == primary::kKey) {
    if (const auto k = primary::parse_key(m->body)) {
      if (k->title == "PROGRAM_XXX_STARTED") {
        ++programs_started_;
      } else if (k->title == "PROGRAM_XXX_STOPPED") {
        ++programs_stopped_;
      }
    }
  } else if (m->type == primary::kRuntimeException) {
    ++runtime_exceptions_;
  }
}

void PrimaryClient::step(std::int64_t now_ns) {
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
    start_ns_ = now_ns;
  }
  if (rx_.fill(stream_) != IoStatus::kOk) {
    failed_ = true;
    stream_.close();
    connected_ = false;
    return;
  }
  while (true) {
    primary::FrameView f;
    std::size_t used = 0;
    const auto res = primary::next_frame(rx_.data(), f, used);
    if (res == primary::FrameResult::kNeedMore) {
      break;
    }
    if (res == primary::FrameResult::kInvalid) {
      failed_ = true;
      stream_.close();
      connected_ = false;
      return;
    }
    handle(f);
    rx_.consume(used);
  }
  if (!has_version_ && now_ns - start_ns_ > kVersionWaitNs) {
    failed_ = true;  // no VERSION message within 2 s: not a UR controller
    stream_.close();
    connected_ = false;
    return;
  }
  if (tx_.flush(stream_) != IoStatus::kOk) {
    failed_ = true;
    stream_.close();
    connected_ = false;
  }
}

}  // namespace labmm::drivers::ur
