#pragma once
// The controller side of RTDE (30004): protocol version, controller version, output and input
// recipes answered with the official types (NOT_FOUND, IN_USE), start / pause, data packages at
// the requested rate, input packages written into the registers. One client at a time.
#include <array>
#include <string>
#include <vector>

#include "labmm/core/runtime/hal/connectable_stream.hpp"
#include "labmm/drivers/sim/ur_emulator/controller_io.hpp"
#include "labmm/drivers/ur/rtde_codec.hpp"
#include "labmm/drivers/ur/rtde_recipe.hpp"
#include "labmm/drivers/ur/stream_buffer.hpp"
#include "labmm/drivers/ur/wire.hpp"

namespace labmm::drivers::sim {

class RtdeServer {
 public:
  RtdeServer(core::runtime::ConnectableStream& stream, ControllerIo& io,
             ur::rtde::ControllerVersion version, double max_rate_hz);
  // Input fields another (imaginary) client owns: SETUP_INPUTS naming them answers IN_USE.
  void reserve_input(std::string name) { reserved_.push_back(std::move(name)); }
  // One controller cycle: serve requests, then stream if it is due.
  void step();
  bool streaming() const { return streaming_; }
  bool connected() const { return connected_; }
  std::uint64_t packages_sent() const { return sent_; }

 private:
  void handle(const ur::rtde::FrameView& f);
  void reply(std::size_t n);
  void send_outputs();
  void write_value(ur::BeWriter& w, const ur::RtdeFieldRef& f);
  void apply_inputs(const ur::RtdeRecipe& r, std::span<const std::byte> values);
  void reset();

  core::runtime::ConnectableStream& stream_;
  ControllerIo& io_;
  ur::rtde::ControllerVersion version_;
  double max_rate_hz_;
  ur::RxBuffer rx_{8192};
  ur::TxBuffer tx_{65536};
  std::array<std::byte, ur::rtde::kMaxFrameBytes> scratch_{};
  std::vector<std::string> reserved_;
  std::uint16_t protocol_ = 1;
  ur::RtdeRecipe outputs_;
  std::array<ur::RtdeRecipe, 4> inputs_{};
  std::size_t input_count_ = 0;
  double rate_hz_ = 0.0;
  double send_phase_ = 0.0;
  bool streaming_ = false;
  bool connected_ = false;
  std::uint64_t sent_ = 0;
};

}  // namespace labmm::drivers::sim
