#include "labmm/drivers/ur/rtde_client.hpp"

#include <algorithm>
#include <cstring>

namespace labmm::drivers::ur {

using core::runtime::IoStatus;
using core::runtime::OpenStatus;

namespace {
constexpr int kMaxUnexpectedReplies = 5;
}

const char* to_string(RtdeError e) {
  switch (e) {
    case RtdeError::kNone:
      return "none";
    case RtdeError::kRefused:
      return "connection refused (RTDE port closed)";
    case RtdeError::kUnreachable:
      return "controller unreachable";
    case RtdeError::kTimeout:
      return "no reply within the timeout";
    case RtdeError::kClosed:
      return "connection closed by the controller";
    case RtdeError::kRejected:
      return "request rejected";
    case RtdeError::kFieldNotFound:
      return "RTDE field NOT_FOUND";
    case RtdeError::kInputInUse:
      return "RTDE input IN_USE by another client";
    case RtdeError::kProtocol:
      return "malformed RTDE frame";
  }
  return "?";
}

RtdeClient::RtdeClient(core::runtime::ConnectableStream& stream, RtdeClientConfig config)
    : stream_(stream), config_(std::move(config)) {}

void RtdeClient::close() {
  stream_.close();
  rx_.clear();
  tx_.clear();
  state_ = RtdeState::kClosed;
}

void RtdeClient::start(std::int64_t now_ns) {
  close();
  error_ = RtdeError::kNone;
  error_field_len_ = 0;
  protocol_ = 2;
  fresh_ = false;
  state_ = RtdeState::kConnecting;
  request_ns_ = now_ns;
}

void RtdeClient::fail(RtdeError e) {
  stream_.close();
  state_ = RtdeState::kFailed;
  error_ = e;
}

void RtdeClient::send(std::size_t n, std::int64_t now_ns) {
  if (n == 0 || !tx_.append(std::span<const std::byte>(scratch_).first(n))) {
    fail(RtdeError::kProtocol);
    return;
  }
  request_ns_ = now_ns;
  unexpected_ = 0;
}

bool RtdeClient::check_types(std::string_view types, const RtdeRecipe& r) {
  std::size_t i = 0;
  bool ok = true;
  for_each_csv(types, [&](std::string_view t) {
    if (!ok) {
      return;
    }
    if (t == "NOT_FOUND" || t == "IN_USE") {
      const auto n = r.name(i);
      error_field_len_ = std::min(n.size(), error_field_.size());
      std::copy_n(n.begin(), error_field_len_, error_field_.begin());
      fail(t == "IN_USE" ? RtdeError::kInputInUse : RtdeError::kFieldNotFound);
      ok = false;
    }
    ++i;
  });
  if (ok && i != r.size()) {
    fail(RtdeError::kProtocol);
    ok = false;
  }
  return ok;
}

void RtdeClient::step(std::int64_t now_ns) {
  if (state_ == RtdeState::kClosed || state_ == RtdeState::kFailed) {
    return;
  }
  if (state_ == RtdeState::kConnecting) {
    const auto st = stream_.open_step();
    if (st == OpenStatus::kInProgress) {
      if (now_ns - request_ns_ > config_.request_timeout_ns) {
        fail(RtdeError::kTimeout);
      }
      return;
    }
    if (st != OpenStatus::kConnected) {
      fail(st == OpenStatus::kRefused ? RtdeError::kRefused : RtdeError::kUnreachable);
      return;
    }
    outputs_.clear();
    if (!outputs_.add_csv(config_.outputs)) {
      fail(RtdeError::kFieldNotFound);
      return;
    }
    if (!outputs_.find("timestamp")) {
      RtdeRecipe with_ts;
      with_ts.add("timestamp");
      with_ts.add_csv(outputs_.names_csv());
      outputs_ = with_ts;
    }
    inputs_.clear();
    if (!config_.inputs.empty() && !inputs_.add_csv(config_.inputs)) {
      fail(RtdeError::kFieldNotFound);
      return;
    }
    state_ = RtdeState::kProtocolVersion;
    send(rtde::write_request_protocol_version(scratch_, 2), now_ns);
  }
  if (rx_.fill(stream_) != IoStatus::kOk) {
    fail(RtdeError::kClosed);
    return;
  }
  while (state_ != RtdeState::kFailed) {
    rtde::FrameView f;
    std::size_t used = 0;
    const auto res = rtde::next_frame(rx_.data(), f, used);
    if (res == rtde::FrameResult::kNeedMore) {
      if (rx_.full()) {
        fail(RtdeError::kProtocol);
      }
      break;
    }
    if (res == rtde::FrameResult::kInvalid) {
      fail(RtdeError::kProtocol);
      break;
    }
    handle(f, now_ns);
    rx_.consume(used);
  }
  if (state_ == RtdeState::kFailed) {
    return;
  }
  if (tx_.flush(stream_) != IoStatus::kOk) {
    fail(RtdeError::kClosed);
    return;
  }
  if (state_ == RtdeState::kStreaming) {
    if (now_ns - last_package_ns_ > config_.data_timeout_ns) {
      fail(RtdeError::kTimeout);
    }
  } else if (now_ns - request_ns_ > config_.request_timeout_ns) {
    fail(RtdeError::kTimeout);
  }
}

void RtdeClient::handle(const rtde::FrameView& f, std::int64_t now_ns) {
  if (f.type == rtde::kTextMessage) {
    return;  // controller warnings; not a reply
  }
  auto unexpected = [&] {
    if (++unexpected_ > kMaxUnexpectedReplies) {
      fail(RtdeError::kProtocol);
    }
  };
  switch (state_) {
    case RtdeState::kProtocolVersion: {
      if (f.type != rtde::kRequestProtocolVersion) {
        return unexpected();
      }
      const auto ok = rtde::parse_accepted(f.payload);
      if (!ok) {
        return fail(RtdeError::kProtocol);
      }
      if (!*ok) {
        if (protocol_ == 2) {
          protocol_ = 1;  // fall back to version 1
          send(rtde::write_request_protocol_version(scratch_, 1), now_ns);
          return;
        }
        return fail(RtdeError::kRejected);
      }
      state_ = RtdeState::kControllerVersion;
      send(rtde::write_get_urcontrol_version(scratch_), now_ns);
      return;
    }
    case RtdeState::kControllerVersion: {
      if (f.type != rtde::kGetUrcontrolVersion) {
        return unexpected();
      }
      const auto v = rtde::parse_urcontrol_version(f.payload);
      if (!v) {
        return fail(RtdeError::kProtocol);
      }
      version_ = *v;
      const double max_hz = version_.major < 5 ? 125.0 : 500.0;
      rate_hz_ = (config_.frequency_hz <= 0.0 || config_.frequency_hz > max_hz)
                     ? max_hz
                     : config_.frequency_hz;
      state_ = RtdeState::kSetupOutputs;
      send(rtde::write_setup_outputs(scratch_, protocol_, rate_hz_, outputs_.names_csv()), now_ns);
      return;
    }
    case RtdeState::kSetupOutputs: {
      if (f.type != rtde::kSetupOutputs) {
        return unexpected();
      }
      const auto r = rtde::parse_setup_reply(f.payload, protocol_ >= 2);
      if (!r) {
        return fail(RtdeError::kProtocol);
      }
      if (!check_types(r->types, outputs_)) {
        return;
      }
      outputs_.id = r->recipe_id;
      if (inputs_.empty()) {
        state_ = RtdeState::kStarting;
        send(rtde::write_start(scratch_), now_ns);
      } else {
        state_ = RtdeState::kSetupInputs;
        send(rtde::write_setup_inputs(scratch_, inputs_.names_csv()), now_ns);
      }
      return;
    }
    case RtdeState::kSetupInputs: {
      if (f.type != rtde::kSetupInputs) {
        return unexpected();
      }
      const auto r = rtde::parse_setup_reply(f.payload, true);
      if (!r) {
        return fail(RtdeError::kProtocol);
      }
      if (!check_types(r->types, inputs_)) {
        return;
      }
      inputs_.id = r->recipe_id;
      state_ = RtdeState::kStarting;
      send(rtde::write_start(scratch_), now_ns);
      return;
    }
    case RtdeState::kStarting: {
      if (f.type != rtde::kStart) {
        return unexpected();
      }
      const auto ok = rtde::parse_accepted(f.payload);
      if (!ok || !*ok) {
        return fail(ok ? RtdeError::kRejected : RtdeError::kProtocol);
      }
      state_ = RtdeState::kStreaming;
      last_package_ns_ = now_ns;
      return;
    }
    case RtdeState::kStreaming: {
      if (f.type != rtde::kDataPackage) {
        return;
      }
      const auto p = rtde::parse_data_package(f.payload, protocol_ >= 2);
      if (!p || p->values.size() != outputs_.payload_bytes() ||
          (protocol_ >= 2 && p->recipe_id != outputs_.id)) {
        return fail(RtdeError::kProtocol);
      }
      if (fresh_) {
        ++skipped_;  // the previous package was never read: keep only the newest
      }
      std::memcpy(latest_.data(), p->values.data(), p->values.size());
      fresh_ = true;
      ++packages_;
      last_package_ns_ = now_ns;
      return;
    }
    default:
      return;
  }
}

bool RtdeClient::send_inputs(std::span<const std::byte> values) {
  if (state_ != RtdeState::kStreaming || inputs_.empty() ||
      values.size() != inputs_.payload_bytes()) {
    return false;
  }
  const std::size_t n = rtde::write_data_package(scratch_, true, inputs_.id, values);
  return n > 0 && tx_.append(std::span<const std::byte>(scratch_).first(n));
}

}  // namespace labmm::drivers::ur
