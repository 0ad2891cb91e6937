#pragma once
// A driver and an emulator wired in memory, stepped in lock-step virtual time (2 ms frames):
// each frame the driver steps first (reads the newest state, writes its command), then the
// emulator runs its controller cycle (reads the command, moves, publishes the state).
#include <cmath>
#include <cstdint>
#include <memory>

#include "labmm/drivers/sim/ur_emulator/memory_link.hpp"
#include "labmm/drivers/sim/ur_emulator/ur_emulator.hpp"
#include "labmm/drivers/ur/ur_driver.hpp"

namespace labmm::test {

struct SimRig {
  explicit SimRig(bool start_running = true, drivers::ur::UrDriverConfig cfg = {}) {
    emu_config.start_running = start_running;
    emulator = std::make_unique<drivers::sim::UrEmulator>(emu_config, link.emulator_streams());
    cfg.script.reverse_port = drivers::sim::MemoryLink::kReversePort;
    cfg.script.trajectory_port = drivers::sim::MemoryLink::kTrajectoryPort;
    cfg.script.script_command_port = drivers::sim::MemoryLink::kScriptCommandPort;
    driver = std::make_unique<drivers::ur::UrDriver>(
        cfg, drivers::ur::UrDriverStreams{link.rtde.client(), link.primary.client(),
                                          link.dashboard.client(), link.reverse.server(),
                                          link.trajectory.server(), link.script_command.server(),
                                          &link.script_sender.server()});
  }
  // A new controller on the same ports (the old one went away).
  void restart_emulator(bool start_running = true) {
    link.shutdown_robot();
    emulator.reset();
    emu_config.start_running = start_running;
    emulator = std::make_unique<drivers::sim::UrEmulator>(emu_config, link.emulator_streams());
  }
  void frame(bool driver_runs = true, bool emulator_runs = true) {
    if (driver_runs) {
      driver->step(now_ns);
    }
    if (emulator_runs) {
      emulator->step(now_ns);
    }
    now_ns += kFrameNs;
  }
  // Frames until pred() holds; false after max_frames.
  template <typename Pred>
  bool run_until(Pred pred, int max_frames) {
    for (int i = 0; i < max_frames; ++i) {
      if (pred()) {
        return true;
      }
      frame();
    }
    return pred();
  }

  static constexpr std::int64_t kFrameNs = 2'000'000;
  std::int64_t now_ns = 1'000'000'000;
  drivers::sim::MemoryLink link;
  drivers::sim::UrEmulatorConfig emu_config;
  std::unique_ptr<drivers::sim::UrEmulator> emulator;
  std::unique_ptr<drivers::ur::UrDriver> driver;
};

}  // namespace labmm::test
