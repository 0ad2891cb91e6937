#pragma once
// Primary interface client (30001): waits for the VERSION message (2 s), keeps the newest
// RobotModeData and the ConfigurationData / KinematicsInfo (the calibrated model's inputs),
// follows PROGRAM_XXX_STARTED / STOPPED key messages, and uploads URScript text.
#include <array>
#include <cstdint>
#include <string_view>

#include "labmm/core/runtime/hal/connectable_stream.hpp"
#include "labmm/drivers/ur/primary_codec.hpp"
#include "labmm/drivers/ur/stream_buffer.hpp"

namespace labmm::drivers::ur {

class PrimaryClient {
 public:
  explicit PrimaryClient(core::runtime::ConnectableStream& stream) : stream_(stream) {}

  void start(std::int64_t now_ns);
  void close();
  void step(std::int64_t now_ns);

  bool connected() const { return connected_; }
  bool failed() const { return failed_; }
  bool has_version() const { return has_version_; }
  bool has_mode() const { return has_mode_; }
  bool has_config() const { return has_config_; }
  bool has_kinematics() const { return has_kinematics_; }
  // The project name and date views point into the receive buffer: copy what you keep.
  std::uint8_t version_major() const { return major_; }
  std::uint8_t version_minor() const { return minor_; }
  const primary::RobotModeData& mode() const { return mode_; }
  const primary::ConfigurationData& config() const { return config_; }
  const primary::KinematicsInfo& kinematics() const { return kinematics_; }
  std::uint64_t programs_started() const { return programs_started_; }
  std::uint64_t programs_stopped() const { return programs_stopped_; }
  std::uint64_t runtime_exceptions() const { return runtime_exceptions_; }

  // Queues URScript text (a `\n` is appended). False if not connected or too large.
  bool send_script(std::string_view text);

 private:
  void handle(const primary::FrameView& f);

  core::runtime::ConnectableStream& stream_;
  RxBuffer rx_{primary::kMaxFrameBytes + 4096};
  TxBuffer tx_{1 << 17};
  bool started_ = false;
  bool connected_ = false;
  bool failed_ = false;
  bool has_version_ = false;
  bool has_mode_ = false;
  bool has_config_ = false;
  bool has_kinematics_ = false;
  std::uint8_t major_ = 0;
  std::uint8_t minor_ = 0;
  std::int64_t start_ns_ = 0;
  primary::RobotModeData mode_;
  primary::ConfigurationData config_;
  primary::KinematicsInfo kinematics_;
  std::uint64_t programs_started_ = 0;
  std::uint64_t programs_stopped_ = 0;
  std::uint64_t runtime_exceptions_ = 0;
};

}  // namespace labmm::drivers::ur
