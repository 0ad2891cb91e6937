#include "labmm/drivers/sim/puma/sim_puma_bus.hpp"

#include "labmm/drivers/can_wheels/base_controller.hpp"

namespace labmm::drivers::sim::puma {

namespace cw = can_wheels;
using core::runtime::CanFrame;
using core::runtime::CanStatus;

namespace {

SimPumaDriveParams with_device(SimPumaDriveParams p, std::uint8_t device) {
  p.device = device;
  return p;
}

}  // namespace

SimPumaBus::SimPumaBus(core::runtime::CanPort& port, const cw::BaseConfig& config,
                       const SimPumaDriveParams& drive_params)
    : port_(port),
      config_(config),
      drives_{SimPumaDrive(with_device(drive_params, config.device[0])),
              SimPumaDrive(with_device(drive_params, config.device[1])),
              SimPumaDrive(with_device(drive_params, config.device[2])),
              SimPumaDrive(with_device(drive_params, config.device[3]))} {}

void SimPumaBus::send_error(std::uint32_t error_class) {
  CanFrame f;
  f.error = true;
  f.id = error_class;
  f.len = 8;
  port_.try_send(f);
}

void SimPumaBus::inject_bus_off(std::int64_t now_ns, std::int64_t duration_ns) {
  bus_off_ = true;
  bus_off_until_ns_ = now_ns + duration_ns;
  send_error(cw::kCanErrorBusOff);
}

void SimPumaBus::step(std::int64_t now_ns) {
  if (now_ns_ < 0) now_ns_ = now_ns;
  // Physics first, up to now in fixed sub-steps (the last one may be shorter).
  while (now_ns_ < now_ns) {
    const std::int64_t dt = now_ns - now_ns_ < kSubstepNs ? now_ns - now_ns_ : kSubstepNs;
    now_ns_ += dt;
    for (auto& d : drives_) d.advance(static_cast<double>(dt) * 1e-9, now_ns_);
  }
  if (bus_off_ && now_ns >= bus_off_until_ns_) {
    bus_off_ = false;
    send_error(cw::kCanErrorRestarted);
  }
  CanFrame frame;
  for (int i = 0; i < kMaxFramesPerStep && port_.try_receive(frame) == CanStatus::kOk; ++i) {
    ++stats_.frames_in;
    if (bus_off_) {
      ++stats_.frames_lost;
      continue;
    }
    std::uint8_t sys_index = 0;
    std::uint8_t sys_device = 0;
    if (cw::is_system_frame(frame, sys_index, sys_device)) {
      for (auto& d : drives_) {
        if (sys_device == cw::kBroadcastDevice || sys_device == d.device()) {
          d.handle_system(sys_index, now_ns);
        }
      }
      continue;
    }
    cw::PumaMessage m;
    if (!cw::parse(frame, m)) {
      ++stats_.foreign;
      continue;
    }
    bool mine = false;
    for (auto& d : drives_) {
      if (m.device == d.device() || m.device == cw::kBroadcastDevice) {
        d.handle(m, now_ns, port_);
        mine = true;
      }
    }
    if (!mine) ++stats_.foreign;
  }
}

core::robot::WheelSpeeds SimPumaBus::wheel_speeds_radps() const {
  core::robot::WheelSpeeds w{};
  for (std::size_t i = 0; i < w.size(); ++i) {
    const double sign = config_.direction[i] < 0 ? -1.0 : 1.0;
    w[i] = sign * cw::motor_rpm_to_wheel_radps(drives_[i].motor_rpm(), config_.gear_ratio);
  }
  return w;
}

core::robot::WheelSpeeds SimPumaBus::wheel_positions_rad() const {
  core::robot::WheelSpeeds w{};
  for (std::size_t i = 0; i < w.size(); ++i) {
    const double sign = config_.direction[i] < 0 ? -1.0 : 1.0;
    w[i] = sign * cw::motor_rev_to_wheel_rad(drives_[i].motor_rev(), config_.gear_ratio);
  }
  return w;
}

}  // namespace labmm::drivers::sim::puma
