#pragma once
// A base controller and four simulated Puma drives on the two ends of a socketpair CAN bus, in
// virtual time: every period the controller steps, then the drives integrate and answer.
#include "labmm/drivers/can_wheels/base_controller.hpp"
#include "labmm/drivers/linux/socketpair_can_port.hpp"
#include "labmm/drivers/sim/puma/sim_puma_bus.hpp"

namespace labmm::test {

struct BaseRig {
  drivers::linux::SocketpairCanPort host_port;
  drivers::linux::SocketpairCanPort drive_port;
  drivers::can_wheels::BaseConfig config;
  bool connected = drivers::linux::SocketpairCanPort::connect(host_port, drive_port);
  drivers::sim::puma::SimPumaBus bus{drive_port, config};
  drivers::can_wheels::BaseController controller{host_port, config};
  std::int64_t now_ns = 1'000'000'000;
  core::runtime::BaseSafetyMsg safety{};

  BaseRig() {
    bus.step(now_ns);
    controller.start(now_ns);
  }

  std::int64_t period() const { return config.control_period_ns; }

  // One control period: the controller steps at now, the drives answer 1 ms later.
  void cycle() {
    controller.step(now_ns);
    bus.step(now_ns + 1'000'000);
    now_ns += period();
    bus.step(now_ns);
  }
  void run(int periods) {
    for (int i = 0; i < periods; ++i) cycle();
  }
  // Commands published every period (stamped now) for `periods` periods.
  void drive(double vx, double vy, double w, int periods) {
    for (int i = 0; i < periods; ++i) {
      controller.set_command({now_ns, vx, vy, w});
      cycle();
    }
  }
  // Runs until the mode is reached (false after max_periods).
  bool run_until(core::runtime::BaseMode mode, int max_periods) {
    for (int i = 0; i < max_periods; ++i) {
      if (controller.state().mode == mode) return true;
      cycle();
    }
    return controller.state().mode == mode;
  }
  void press_estop(bool pressed) {
    safety.estop_pressed = pressed;
    safety.stamp_ns = now_ns;
    controller.set_safety(safety);
  }
  void request_enable() {
    ++safety.enable_requests;
    controller.set_safety(safety);
  }
};

}  // namespace labmm::test
