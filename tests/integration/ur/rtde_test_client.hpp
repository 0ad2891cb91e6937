#pragma once
// A minimal RTDE client over RawTcpClient for tests: protocol 2, one output recipe at a given
// frequency, start, and the arrival time of every data package.
#include <array>
#include <chrono>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "labmm/drivers/ur/rtde_codec.hpp"
#include "raw_tcp_client.hpp"

namespace labmm::test {

class RtdeTestClient {
 public:
  using Clock = std::chrono::steady_clock;

  bool connect(std::uint16_t port) { return tcp_.connect(port); }
  RawTcpClient& tcp() { return tcp_; }

  bool send(std::size_t n) {
    return n > 0 && tcp_.send_all(std::string_view(reinterpret_cast<const char*>(out_.data()), n));
  }
  std::array<std::byte, 65536>& out() { return out_; }

  // The next whole frame (type and payload), or nullopt after timeout_ms.
  std::optional<std::pair<std::uint8_t, std::string>> next(int timeout_ms) {
    const auto end = Clock::now() + std::chrono::milliseconds(timeout_ms);
    while (true) {
      if (buf_.size() >= 3) {
        const std::size_t size =
            (static_cast<std::size_t>(static_cast<unsigned char>(buf_[0])) << 8) |
            static_cast<unsigned char>(buf_[1]);
        if (size < 3) {
          return std::nullopt;
        }
        if (buf_.size() >= size) {
          std::pair<std::uint8_t, std::string> f{static_cast<std::uint8_t>(buf_[2]),
                                                 buf_.substr(3, size - 3)};
          buf_.erase(0, size);
          return f;
        }
      }
      const auto left =
          std::chrono::duration_cast<std::chrono::milliseconds>(end - Clock::now()).count();
      if (left <= 0 || tcp_.closed()) {
        return std::nullopt;
      }
      buf_ += tcp_.recv_some(static_cast<int>(left));
    }
  }
  // The next frame of a type, skipping others (data packages, text messages).
  std::optional<std::string> expect(std::uint8_t type, int timeout_ms) {
    const auto end = Clock::now() + std::chrono::milliseconds(timeout_ms);
    while (Clock::now() < end) {
      auto f = next(static_cast<int>(
          std::chrono::duration_cast<std::chrono::milliseconds>(end - Clock::now()).count() + 1));
      if (!f) {
        return std::nullopt;
      }
      if (f->first == type) {
        return f->second;
      }
    }
    return std::nullopt;
  }
  static std::span<const std::byte> bytes(const std::string& s) {
    return {reinterpret_cast<const std::byte*>(s.data()), s.size()};
  }

  // Protocol 2, outputs `names` at `hz`, start: true when every step was accepted.
  bool handshake(std::string_view names, double hz) {
    namespace r = drivers::ur::rtde;
    if (!send(r::write_request_protocol_version(out_, 2))) {
      return false;
    }
    auto v = expect(r::kRequestProtocolVersion, 1000);
    if (!v || !r::parse_accepted(bytes(*v)).value_or(false)) {
      return false;
    }
    if (!send(r::write_setup_outputs(out_, 2, hz, names))) {
      return false;
    }
    auto s = expect(r::kSetupOutputs, 1000);
    if (!s) {
      return false;
    }
    const auto reply = r::parse_setup_reply(bytes(*s), true);
    if (!reply || reply->recipe_id == 0) {
      return false;
    }
    if (!send(r::write_start(out_))) {
      return false;
    }
    auto st = expect(r::kStart, 1000);
    return st && r::parse_accepted(bytes(*st)).value_or(false);
  }

 private:
  RawTcpClient tcp_;
  std::string buf_;
  std::array<std::byte, 65536> out_{};
};

}  // namespace labmm::test
