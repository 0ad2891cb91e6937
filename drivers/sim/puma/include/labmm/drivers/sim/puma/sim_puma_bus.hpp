#pragma once
// The simulated Ridgeback drive bus: four SimPumaDrive on the drives' end of a CanPort (the
// socketpair's other end in simulation and tests, vcan0 in the QEMU test). step(now) integrates
// the drives up to now in fixed sub-steps, then answers every frame waiting, so a run in
// virtual time is deterministic. The Bullet world moves the base from wheel_speeds_radps().
//
// Fault injection: a silent drive, a power cycle, and bus-off (an error frame with
// CAN_ERR_BUSOFF to the host, every frame lost for the duration, then CAN_ERR_RESTARTED, as
// the host's CAN controller reports a bus-off and its restart-ms restart).
#include <array>
#include <cstdint>

#include "labmm/core/robot/mecanum_kinematics.hpp"
#include "labmm/core/runtime/hal/can_port.hpp"
#include "labmm/drivers/can_wheels/base_config.hpp"
#include "labmm/drivers/sim/puma/sim_puma_drive.hpp"

namespace labmm::drivers::sim::puma {

struct SimPumaBusStats {
  std::uint64_t frames_in = 0;
  std::uint64_t frames_lost = 0;  // arrived while bus-off
  std::uint64_t foreign = 0;      // not for any simulated drive
};

class SimPumaBus {
 public:
  static constexpr std::int64_t kSubstepNs = 1'000'000;
  // Frames handled per step at most (a bounded step, whatever the host sends).
  static constexpr int kMaxFramesPerStep = 512;

  // Devices, directions and gear come from the host's configuration: the simulated robot is
  // wired as the real one.
  SimPumaBus(core::runtime::CanPort& port, const can_wheels::BaseConfig& config,
             const SimPumaDriveParams& drive_params = {});

  void step(std::int64_t now_ns);

  // Wheel speeds and angles in labmm's order, signs folded (+ drives the robot forward).
  core::robot::WheelSpeeds wheel_speeds_radps() const;
  core::robot::WheelSpeeds wheel_positions_rad() const;

  SimPumaDrive& drive(std::size_t wheel) { return drives_[wheel]; }
  const SimPumaDrive& drive(std::size_t wheel) const { return drives_[wheel]; }
  void power_cycle(std::size_t wheel) { drives_[wheel].power_cycle(); }
  void set_silent(std::size_t wheel, bool silent) { drives_[wheel].set_silent(silent); }
  void inject_bus_off(std::int64_t now_ns, std::int64_t duration_ns);
  bool bus_off() const { return bus_off_; }
  const SimPumaBusStats& stats() const { return stats_; }

 private:
  void send_error(std::uint32_t error_class);

  core::runtime::CanPort& port_;
  can_wheels::BaseConfig config_;
  std::array<SimPumaDrive, 4> drives_;
  std::int64_t now_ns_ = -1;
  bool bus_off_ = false;
  std::int64_t bus_off_until_ns_ = 0;
  SimPumaBusStats stats_;
};

}  // namespace labmm::drivers::sim::puma
