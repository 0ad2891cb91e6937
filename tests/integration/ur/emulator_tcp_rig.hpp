#pragma once
// The emulator alone on loopback TCP, as `labmm ur-emulator` runs it: every robot port a
// listener with several slots, the controller cycle in its own thread on 2 ms boundaries.
// Tests connect their own raw clients to it.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <thread>
#include <vector>

#include "labmm/drivers/linux/tcp_client_stream.hpp"
#include "labmm/drivers/linux/tcp_listener.hpp"
#include "labmm/drivers/linux/tcp_server_stream.hpp"
#include "labmm/drivers/sim/ur_emulator/ur_emulator.hpp"

namespace labmm::test {

class NoPcStreams final : public drivers::sim::StreamFactory {
 public:
  core::runtime::ConnectableStream* client(std::string_view, std::uint16_t) override {
    return nullptr;
  }
};

struct EmulatorPort {
  EmulatorPort(std::uint16_t port, int slots) : listener("127.0.0.1", port) {
    for (int i = 0; i < slots; ++i) {
      streams.push_back(std::make_unique<drivers::linux::TcpServerStream>(listener));
      views.push_back(streams.back().get());
    }
  }
  drivers::linux::TcpListener listener;
  std::vector<std::unique_ptr<drivers::linux::TcpServerStream>> streams;
  std::vector<core::runtime::ConnectableStream*> views;
};

struct EmulatorTcpRig {
  using Clock = std::chrono::steady_clock;
  static constexpr int kSlots = 8;

  EmulatorTcpRig(int offset, double idle_timeout_s)
      : dashboard(port(29999, offset), kSlots),
        primary(port(30001, offset), kSlots),
        secondary(port(30002, offset), kSlots),
        rtde(port(30004, offset), kSlots) {
    drivers::sim::UrEmulatorConfig cfg;
    cfg.start_running = true;
    cfg.idle_timeout_s = idle_timeout_s;
    emulator = std::make_unique<drivers::sim::UrEmulator>(
        cfg, drivers::sim::UrEmulatorStreams{dashboard.views, primary.views, secondary.views,
                                             rtde.views, pc});
    for (auto* p : {&dashboard, &primary, &secondary, &rtde}) {
      listening = listening && p->listener.listen_step() == core::runtime::OpenStatus::kConnected;
    }
    t0 = Clock::now();
    thread = std::thread([this] {
      std::int64_t k = 0;
      while (!quit) {
        std::this_thread::sleep_until(t0 + std::chrono::nanoseconds(k * 2'000'000));
        const auto now =
            std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - t0).count();
        emulator->step(now);
        k = std::max(k + 1, now / 2'000'000 + 1);
      }
    });
  }
  ~EmulatorTcpRig() {
    quit = true;
    thread.join();
  }
  static std::uint16_t port(int base, int offset) {
    return static_cast<std::uint16_t>(base + offset);
  }

  EmulatorPort dashboard, primary, secondary, rtde;
  NoPcStreams pc;
  std::unique_ptr<drivers::sim::UrEmulator> emulator;
  bool listening = true;
  Clock::time_point t0;
  std::thread thread;
  std::atomic<bool> quit{false};
};

}  // namespace labmm::test
