#pragma once
// Start-up (and re-)configuration of the four drives with read-back verification.
//
// Phases, each paced at config_frames_per_period frames per control period so a burst never
// overflows the interface's transmit queue:
//   write:   per drive: voltage disable, speed disable, then every configuration item written
//            and immediately read back (a zero-length frame on the same identifier);
//   verify:  wait until every read-back answered with exactly the bytes written;
//   enable:  per drive: resume (undoes an earlier halt), clear the power-cycled flag, enable
//            speed mode on the encoder reference, set speed 0, read back the control mode
//            and the power flag;
//   confirm: wait until every drive reports speed mode and a cleared power flag.
// A mismatch or a timeout starts the attempt again; after config_attempts it fails: kMismatch
// when the last attempt read back wrong values (a drive refuses the configuration: needs a
// person), kNoAnswer when a drive did not answer (it may be off the bus or resetting: the
// controller waits for it as for stale feedback).
#include <array>
#include <cstdint>

#include "labmm/core/runtime/hal/can_port.hpp"
#include "labmm/drivers/can_wheels/base_config.hpp"
#include "labmm/drivers/can_wheels/puma_codec.hpp"

namespace labmm::drivers::can_wheels {

// One configuration value of a drive, as its bytes on the wire.
struct ConfigItem {
  ApiClass api_class = ApiClass::kConfiguration;
  std::uint8_t api_index = 0;
  std::uint8_t len = 0;
  std::array<std::uint8_t, 4> bytes{};
};

inline constexpr std::size_t kConfigItemCount = 5;
// Speed reference (encoder), encoder lines, and the speed loop's P, I, D gains.
std::array<ConfigItem, kConfigItemCount> config_items(const BaseConfig& config);

class DriveConfigurator {
 public:
  enum class Result : std::uint8_t { kWorking, kDone, kMismatch, kNoAnswer };

  explicit DriveConfigurator(const BaseConfig& config);

  void begin(std::int64_t now_ns);
  bool active() const { return phase_ != Phase::kIdle; }
  // Sends this period's frames and advances. tx_dropped counts frames the port refused.
  Result step(core::runtime::CanPort& port, std::int64_t now_ns, std::uint32_t& tx_dropped,
              bool& link_down);
  // Every parsed frame from the drives while configuring.
  void on_message(const PumaMessage& message);

  int attempt() const { return attempt_; }
  std::uint32_t verify_failures() const { return verify_failures_; }

 private:
  enum class Phase : std::uint8_t { kIdle, kWrite, kVerify, kEnable, kConfirm };
  static constexpr int kWriteFramesPerDrive = 2 + 2 * static_cast<int>(kConfigItemCount);
  static constexpr int kEnableFramesPerDrive = 6;

  core::runtime::CanFrame write_frame(int action) const;
  core::runtime::CanFrame enable_frame(int action) const;
  int drive_index(std::uint8_t device) const;
  void restart(std::int64_t now_ns);
  bool all_verified() const;
  bool all_confirmed() const;

  BaseConfig config_;
  std::array<ConfigItem, kConfigItemCount> items_;
  Phase phase_ = Phase::kIdle;
  int cursor_ = 0;
  int attempt_ = 0;
  bool mismatch_ = false;
  std::int64_t deadline_ns_ = 0;
  std::array<std::array<bool, kConfigItemCount>, 4> verified_{};
  std::array<bool, 4> mode_ok_{};
  std::array<bool, 4> power_clear_{};
  std::uint32_t verify_failures_ = 0;
};

}  // namespace labmm::drivers::can_wheels
