// bench_can: what the CAN path costs.
//   can_frames_per_s       speed set-points encoded, sent through the socketpair port, received
//                          on the other end and decoded (the simulation's bus), median of runs
//   can_frames_vs_raw_socketpair_ratio  the same against bare send/recv of struct can_frame on
//                          the same kind of socketpair (the syscall floor), measured alternately
//   can_cpu_us_per_cycle   thread CPU time of one BaseController::step (drain + control + 15
//                          frames out) against simulated drives, median; p99 beside it
// Usage: bench_can [--seconds S] (per measurement run; default 0.3, 5 runs each)
#include <linux/can.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "labmm/drivers/can_wheels/base_controller.hpp"
#include "labmm/drivers/can_wheels/puma_codec.hpp"
#include "labmm/drivers/linux/socketpair_can_port.hpp"
#include "labmm/drivers/sim/puma/sim_puma_bus.hpp"

namespace {

namespace cw = labmm::drivers::can_wheels;
namespace lx = labmm::drivers::linux;
using labmm::core::runtime::CanFrame;
using labmm::core::runtime::CanStatus;

double now_s(clockid_t clock) {
  timespec ts{};
  clock_gettime(clock, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

constexpr int kBatch = 32;  // frames in flight per round (well under the socket buffer)

// labmm: encode -> port -> port -> parse -> decode. Returns frames per second.
double run_labmm(double seconds, double& checksum) {
  lx::SocketpairCanPort a, b;
  if (!lx::SocketpairCanPort::connect(a, b)) std::abort();
  std::uint64_t frames = 0;
  const double t0 = now_s(CLOCK_MONOTONIC);
  double t = t0;
  while (t - t0 < seconds) {
    for (int round = 0; round < 64; ++round) {
      for (int i = 0; i < kBatch; ++i) {
        if (a.try_send(cw::make_speed_set(static_cast<std::uint8_t>(2 + (i & 3)), i * 3.5)) !=
            CanStatus::kOk) {
          std::abort();
        }
      }
      CanFrame f;
      cw::PumaMessage m;
      for (int i = 0; i < kBatch; ++i) {
        if (b.try_receive(f) != CanStatus::kOk || !cw::parse(f, m)) std::abort();
        double v = 0.0;
        m.q16(v);
        checksum += v;
      }
      frames += kBatch;
    }
    t = now_s(CLOCK_MONOTONIC);
  }
  return static_cast<double>(frames) / (t - t0);
}

// The peer: the same frames as bytes, straight through send/recv (no port, no codec).
double run_raw(double seconds, double& checksum) {
  int fds[2];
  if (::socketpair(AF_UNIX, SOCK_SEQPACKET | SOCK_NONBLOCK, 0, fds) != 0) std::abort();
  std::uint64_t frames = 0;
  const double t0 = now_s(CLOCK_MONOTONIC);
  double t = t0;
  while (t - t0 < seconds) {
    for (int round = 0; round < 64; ++round) {
      for (int i = 0; i < kBatch; ++i) {
        ::can_frame k{};
        k.can_id = 0x02020480u | static_cast<std::uint32_t>(2 + (i & 3)) | CAN_EFF_FLAG;
        k.can_dlc = 4;
        const std::int32_t raw = static_cast<std::int32_t>(i * 3.5 * 65536.0);
        std::memcpy(k.data, &raw, 4);
        if (::send(fds[0], &k, sizeof(k), MSG_DONTWAIT) != sizeof(k)) std::abort();
      }
      for (int i = 0; i < kBatch; ++i) {
        ::can_frame k;
        if (::recv(fds[1], &k, sizeof(k), MSG_DONTWAIT) != sizeof(k)) std::abort();
        std::int32_t raw = 0;
        std::memcpy(&raw, k.data, 4);
        checksum += raw / 65536.0;
      }
      frames += kBatch;
    }
    t = now_s(CLOCK_MONOTONIC);
  }
  ::close(fds[0]);
  ::close(fds[1]);
  return static_cast<double>(frames) / (t - t0);
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = 0.3;
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::strcmp(argv[i], "--seconds") == 0) seconds = std::atof(argv[i + 1]);
  }
  constexpr int kRuns = 5;
  std::vector<double> labmm_fps, raw_fps, ratios;
  double checksum = 0.0;
  for (int r = 0; r < kRuns; ++r) {  // alternate, so both see the same machine load
    labmm_fps.push_back(run_labmm(seconds, checksum));
    raw_fps.push_back(run_raw(seconds, checksum));
    ratios.push_back(labmm_fps.back() / raw_fps.back());
  }

  // Controller cycle cost against the simulated drives (the drives' time is not counted).
  lx::SocketpairCanPort host, drives;
  if (!lx::SocketpairCanPort::connect(host, drives)) return 1;
  cw::BaseConfig config;
  labmm::drivers::sim::puma::SimPumaBus bus(drives, config);
  cw::BaseController controller(host, config);
  std::int64_t t = 1'000'000'000;
  bus.step(t);
  controller.start(t);
  std::vector<double> cycle_us;
  const std::uint64_t sent_before = host.stats().sent;
  int running_cycles = 0;
  for (int i = 0; i < 3000; ++i) {
    controller.set_command({t, 0.4 * (i % 200 < 100 ? 1 : -1), 0.2, 0.3});
    const double c0 = now_s(CLOCK_THREAD_CPUTIME_ID);
    controller.step(t);
    const double c1 = now_s(CLOCK_THREAD_CPUTIME_ID);
    if (controller.state().mode == labmm::core::runtime::BaseMode::kRunning) {
      cycle_us.push_back((c1 - c0) * 1e6);
      ++running_cycles;
    }
    bus.step(t + 1'000'000);
    t += config.control_period_ns;
    bus.step(t);
  }
  if (cycle_us.empty()) return 1;
  std::vector<double> sorted = cycle_us;
  std::sort(sorted.begin(), sorted.end());
  const double p99 = sorted[sorted.size() * 99 / 100];
  const double frames_per_cycle = static_cast<double>(host.stats().sent - sent_before) / 3000.0;

  std::fprintf(stderr, "checksum %.1f, %d running cycles, odometry x %.3f m\n", checksum,
               running_cycles, controller.odometry().x_m);
  std::printf("RESULT can_frames_per_s %.0f frames/s\n", median(labmm_fps));
  std::printf("RESULT can_raw_socketpair_frames_per_s %.0f frames/s\n", median(raw_fps));
  std::printf("RESULT can_frames_vs_raw_socketpair_ratio %.3f x\n", median(ratios));
  std::printf("RESULT can_frames_per_cycle %.2f frames\n", frames_per_cycle);
  std::printf("RESULT can_cpu_us_per_cycle_p99 %.2f us\n", p99);
  std::printf("RESULT can_cpu_us_per_cycle %.2f us\n", median(cycle_us));
  return 0;
}
