// bench_ur: the UR driver's figures.
//   virtual time (in memory, 60 s at 500 Hz): CPU per driver cycle, allocations per cycle
//     (global operator new replaced in this binary, counted only inside UrDriver::step), missed
//     cycles (controller cycles minus commands the emulated script received);
//   wall clock (loopback TCP, SCHED_FIFO when permitted, 10 s): command-to-state round trip
//     (a new servoj target until RTDE's target_q reports it) and the miss ratio.
// Usage: bench_ur [--seconds-virtual S] [--seconds-wall S]
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <new>
#include <vector>

#include "sim_rig.hpp"
#include "tcp_rig.hpp"

namespace {
std::atomic<bool> g_counting{false};
std::atomic<std::uint64_t> g_allocs{0};
}  // namespace

void* operator new(std::size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) {
    g_allocs.fetch_add(1, std::memory_order_relaxed);
  }
  if (void* p = std::malloc(n == 0 ? 1 : n)) {
    return p;
  }
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  return operator new(n);
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}

namespace {

using Clock = std::chrono::steady_clock;

double percentile(std::vector<double> v, double q) {
  if (v.empty()) {
    return 0.0;
  }
  std::sort(v.begin(), v.end());
  const std::size_t i = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5);
  return v[i];
}

labmm::core::runtime::ArmSetpointMsg wave(std::uint32_t resume, const std::array<double, 6>& q0,
                                          double t) {
  labmm::core::runtime::ArmSetpointMsg sp;
  sp.mode = labmm::core::runtime::ArmControlMode::kServoj;
  sp.resume_count = resume;
  sp.q_rad = q0;
  for (std::size_t i = 0; i < 6; ++i) {
    sp.q_rad[i] +=
        0.3 * (std::sin(0.5 * t + static_cast<double>(i)) - std::sin(static_cast<double>(i)));
  }
  return sp;
}

}  // namespace

int main(int argc, char** argv) {
  double virtual_s = 60.0;
  double wall_s = 10.0;
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::strcmp(argv[i], "--seconds-virtual") == 0) {
      virtual_s = std::atof(argv[++i]);
    } else if (std::strcmp(argv[i], "--seconds-wall") == 0) {
      wall_s = std::atof(argv[++i]);
    }
  }

  // --- virtual time ---
  labmm::test::SimRig rig;
  if (!rig.run_until([&] { return rig.driver->state().control_connected; }, 5000)) {
    std::fprintf(stderr, "bench_ur: the driver did not arm against the emulator\n");
    return 1;
  }
  rig.frame();
  const auto q0 = rig.driver->state().q_rad;
  const auto cmd0 = rig.emulator->runner().commands_received();
  const auto cyc0 = rig.emulator->cycles();
  const int frames = static_cast<int>(virtual_s * 500.0);
  std::vector<double> step_us;
  step_us.reserve(static_cast<std::size_t>(frames));
  std::uint64_t allocs = 0;
  for (int k = 0; k < frames; ++k) {
    rig.driver->set_setpoint(wave(rig.driver->state().resume_count, q0, k * 0.002));
    g_allocs = 0;
    g_counting = true;
    const auto a = Clock::now();
    rig.driver->step(rig.now_ns);
    const auto b = Clock::now();
    g_counting = false;
    allocs += g_allocs.load();
    step_us.push_back(std::chrono::duration<double, std::micro>(b - a).count());
    rig.emulator->step(rig.now_ns);
    rig.now_ns += labmm::test::SimRig::kFrameNs;
  }
  const auto commands = rig.emulator->runner().commands_received() - cmd0;
  const auto cycles = rig.emulator->cycles() - cyc0;
  const double missed = static_cast<double>(cycles) - static_cast<double>(commands);
  std::fprintf(stderr,
               "virtual: %d frames, %llu controller cycles, %llu commands, driver step p50 %.2f us "
               "p99 %.2f us\n",
               frames, static_cast<unsigned long long>(cycles),
               static_cast<unsigned long long>(commands), percentile(step_us, 0.5),
               percentile(step_us, 0.99));

  // --- wall clock over loopback TCP ---
  labmm::test::TcpRig tcp(2300, 100);  // 100 ms keepalive: a shared VM stalls now and then
  const bool rt = labmm::test::TcpRig::make_realtime(70);
  tcp.start();
  bool armed = false;
  for (int k = 0; k < 2500 && !armed; ++k) {
    tcp.driver->step(tcp.wait_driver_slot());
    armed = tcp.driver->state().control_connected;
  }
  if (!armed) {
    std::fprintf(stderr, "bench_ur: the driver did not arm over TCP\n");
    return 1;
  }
  auto hold = tcp.driver->state().q_rad;
  std::vector<double> rtt_us;
  const int wall_frames = static_cast<int>(wall_s * 500.0);
  std::int64_t probe_sent_ns = -1;
  const auto base = tcp.emulator->runner().stale_cycles();
  const auto base_streaming = tcp.emulator->runner().streaming_cycles();
  double current = hold[5];  // the commanded target of joint 6
  for (int k = 0; k < wall_frames; ++k) {
    const std::int64_t t = tcp.wait_rtde();
    const bool start_probe = probe_sent_ns < 0 && k % 25 == 0;
    if (start_probe) {
      current = hold[5] + ((k / 25) % 2 == 0 ? 1e-4 : 0.0);  // 0.05 rad/s: inside every limit
    }
    labmm::core::runtime::ArmSetpointMsg sp;
    sp.mode = labmm::core::runtime::ArmControlMode::kServoj;
    sp.resume_count = tcp.driver->state().resume_count;
    sp.q_rad = hold;
    sp.q_rad[5] = current;
    tcp.driver->set_setpoint(sp);
    if (start_probe) {
      probe_sent_ns = tcp.now_ns();
    }
    tcp.driver->step(t);  // sends the new target; the state it read is still the old one
    if (probe_sent_ns >= 0 && std::abs(tcp.driver->state().target_q_rad[5] - current) < 2e-6 &&
        !start_probe) {
      rtt_us.push_back(static_cast<double>(tcp.now_ns() - probe_sent_ns) * 1e-3);
      probe_sent_ns = -1;
    }
  }
  tcp.stop();
  const auto& runner = tcp.emulator->runner();
  const double wall_miss =
      static_cast<double>(runner.stale_cycles() - base) /
      static_cast<double>(std::max<std::uint64_t>(1, runner.streaming_cycles() - base_streaming));
  std::fprintf(stderr, "wall: SCHED_FIFO %s, %zu round trips, emulator late wake-ups %llu\n",
               rt ? "yes" : "no", rtt_us.size(),
               static_cast<unsigned long long>(tcp.late_wakeups.load()));

  std::printf("RESULT ur_rtt_us_p50 %.1f us\n", percentile(rtt_us, 0.5));
  std::printf("RESULT ur_rtt_us_p99 %.1f us\n", percentile(rtt_us, 0.99));
  std::printf("RESULT ur_cpu_us_per_cycle %.2f us\n", percentile(step_us, 0.5));
  std::printf("RESULT ur_allocs_per_cycle %.3f allocs\n", static_cast<double>(allocs) / frames);
  std::printf("RESULT ur_missed_cycles %.0f cycles\n", missed);
  std::printf("RESULT ur_wall_miss_ratio %.5f fraction\n", wall_miss);
  return 0;
}
