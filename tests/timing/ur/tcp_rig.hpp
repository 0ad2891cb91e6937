#pragma once
// The driver and the emulator over loopback TCP in wall-clock time: the emulator's controller
// cycle runs in its own thread on 2 ms boundaries; the driver runs on the same boundaries
// shifted by half a period (as the executive's arm task would, between two controller cycles).
#include <poll.h>
#include <pthread.h>
#include <sched.h>

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <thread>

#include "labmm/drivers/linux/tcp_client_stream.hpp"
#include "labmm/drivers/linux/tcp_server_stream.hpp"
#include "labmm/drivers/sim/ur_emulator/ur_emulator.hpp"
#include "labmm/drivers/ur/ur_driver.hpp"

namespace labmm::test {

class TcpFactory final : public drivers::sim::StreamFactory {
 public:
  core::runtime::ConnectableStream* client(std::string_view host, std::uint16_t port) override {
    auto& slot = clients_[{std::string(host), port}];
    if (!slot) {
      slot = std::make_unique<drivers::linux::TcpClientStream>(std::string(host), port);
    }
    return slot.get();
  }

 private:
  std::map<std::pair<std::string, std::uint16_t>, std::unique_ptr<drivers::linux::TcpClientStream>>
      clients_;
};

struct TcpRig {
  using Clock = std::chrono::steady_clock;
  static constexpr std::int64_t kPeriodNs = 2'000'000;

  explicit TcpRig(int offset, std::int32_t read_timeout_ms = 20)
      : dash_s("127.0.0.1", port(29999, offset)),
        prim_s("127.0.0.1", port(30001, offset)),
        sec_s("127.0.0.1", port(30002, offset)),
        rtde_s("127.0.0.1", port(30004, offset)),
        rtde_c("127.0.0.1", port(30004, offset)),
        prim_c("127.0.0.1", port(30001, offset)),
        dash_c("127.0.0.1", port(29999, offset)),
        reverse("127.0.0.1", port(50001, offset)),
        trajectory("127.0.0.1", port(50003, offset)),
        script_command("127.0.0.1", port(50004, offset)) {
    drivers::sim::UrEmulatorConfig ecfg;
    ecfg.start_running = true;
    emulator = std::make_unique<drivers::sim::UrEmulator>(
        ecfg, drivers::sim::UrEmulatorStreams{dash_v, prim_v, sec_v, rtde_v, factory});
    drivers::ur::UrDriverConfig cfg;
    cfg.read_timeout_ms = read_timeout_ms;
    cfg.script.reverse_port = port(50001, offset);
    cfg.script.trajectory_port = port(50003, offset);
    cfg.script.script_command_port = port(50004, offset);
    driver = std::make_unique<drivers::ur::UrDriver>(
        cfg, drivers::ur::UrDriverStreams{rtde_c, prim_c, dash_c, reverse, trajectory,
                                          script_command, nullptr});
    t0 = Clock::now();
  }
  ~TcpRig() { stop(); }

  static std::uint16_t port(int base, int offset) {
    return static_cast<std::uint16_t>(base + offset);
  }
  std::int64_t now_ns() const {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - t0).count();
  }

  // SCHED_FIFO for the calling thread, as the controller and the arm task run on hardware;
  // false (and the thread stays as it was) without the privilege.
  static bool make_realtime(int priority) {
    sched_param p{};
    p.sched_priority = priority;
    return pthread_setschedparam(pthread_self(), SCHED_FIFO, &p) == 0;
  }

  void start() {
    thread = std::thread([this] {
      realtime = make_realtime(80);
      std::int64_t k = 0;
      while (!quit) {
        std::this_thread::sleep_until(t0 + std::chrono::nanoseconds(k * kPeriodNs));
        const std::int64_t woke = now_ns();
        if (woke - k * kPeriodNs > kPeriodNs / 4) {
          ++late_wakeups;
        }
        emulator->step(woke);
        const std::int64_t next = now_ns() / kPeriodNs + 1;
        k = next > k + 1 ? next : k + 1;
      }
    });
  }
  void stop() {
    quit = true;
    if (thread.joinable()) {
      thread.join();
    }
  }
  // Waits (poll, at most 4 ms) for the next RTDE package, as UR's own drivers pace their control
  // loop on the controller's stream; returns the time to step the driver at.
  std::int64_t wait_rtde() {
    pollfd p{rtde_c.fd(), POLLIN, 0};
    if (p.fd < 0 || !driver->rtde().streaming()) {
      return wait_driver_slot();  // reconnecting: keep the 2 ms rhythm instead of spinning
    }
    ::poll(&p, 1, 4);
    return now_ns();
  }
  // Sleeps to the driver's next slot (half a period after a controller cycle); returns its time.
  std::int64_t wait_driver_slot() {
    std::int64_t k = now_ns() / kPeriodNs + 1;
    std::this_thread::sleep_until(t0 + std::chrono::nanoseconds(k * kPeriodNs + kPeriodNs / 2));
    return now_ns();
  }

  drivers::linux::TcpServerStream dash_s, prim_s, sec_s, rtde_s;
  std::array<core::runtime::ConnectableStream*, 1> dash_v{&dash_s}, prim_v{&prim_s}, sec_v{&sec_s},
      rtde_v{&rtde_s};
  drivers::linux::TcpClientStream rtde_c, prim_c, dash_c;
  drivers::linux::TcpServerStream reverse, trajectory, script_command;
  TcpFactory factory;
  std::unique_ptr<drivers::sim::UrEmulator> emulator;
  std::unique_ptr<drivers::ur::UrDriver> driver;
  Clock::time_point t0;
  std::thread thread;
  std::atomic<bool> quit{false};
  std::atomic<bool> realtime{false};
  std::atomic<std::uint64_t> late_wakeups{0};  // controller cycles started > 0.5 ms late
};

}  // namespace labmm::test
