#include "labmm/test/platform_wakeup_probe.hpp"

#include <time.h>

#include <algorithm>
#include <thread>

#include "labmm/drivers/linux/rt_thread.hpp"

namespace labmm::test {

namespace {

std::int64_t now_ns() {
  timespec ts{};
  ::clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

// One CPU's sleeper: the first boundary 10 ms ahead, so every thread is configured and faulted in
// before it counts. Storage is reserved before the loop; nothing allocates while it samples.
std::vector<std::int64_t> sample_cpu(int cpu, std::int64_t start_ns, std::int64_t periods,
                                     std::int64_t work_ns, int fifo_priority) {
  drivers::linux::configure_current_thread({cpu, fifo_priority, false});
  std::vector<std::int64_t> lateness;
  lateness.reserve(static_cast<std::size_t>(periods));
  for (std::int64_t i = 0; i < periods; ++i) {
    const std::int64_t due = start_ns + i * 1'000'000;
    timespec ts{static_cast<time_t>(due / 1'000'000'000), static_cast<long>(due % 1'000'000'000)};
    while (::clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) != 0) {
    }
    const std::int64_t woke = now_ns();
    lateness.push_back(woke - due);
    while (now_ns() - woke < work_ns) {
    }
  }
  return lateness;
}

}  // namespace

WakeupProbeResult probe_platform_wakeups(double seconds, std::int64_t slack_ns, int fifo_priority) {
  const auto periods = static_cast<std::int64_t>(seconds * 1000.0);
  const std::int64_t start = now_ns() + 10'000'000;
  std::vector<std::int64_t> all;
  std::thread load([&] { (void)sample_cpu(1, start, periods, 300'000, fifo_priority); });
  std::thread measured([&] { all = sample_cpu(0, start, periods, 50'000, fifo_priority); });
  measured.join();
  load.join();
  WakeupProbeResult r;
  r.wakeups = all.size();
  if (all.empty()) return r;
  r.late = static_cast<std::uint64_t>(
      std::count_if(all.begin(), all.end(), [&](std::int64_t l) { return l > slack_ns; }));
  r.worst_ns = *std::max_element(all.begin(), all.end());
  const auto k = static_cast<std::ptrdiff_t>((all.size() - 1) * 99 / 100);
  std::nth_element(all.begin(), all.begin() + k, all.end());
  r.p99_ns = all[static_cast<std::size_t>(k)];
  return r;
}

WakeupProbeResult merge(const WakeupProbeResult& a, const WakeupProbeResult& b) {
  WakeupProbeResult r;
  r.wakeups = a.wakeups + b.wakeups;
  r.late = a.late + b.late;
  r.worst_ns = std::max(a.worst_ns, b.worst_ns);
  r.p99_ns = std::max(a.p99_ns, b.p99_ns);  // an upper bound of the merged p99
  return r;
}

}  // namespace labmm::test
