#include "labmm/drivers/linux/monotonic_clock.hpp"

#include <cerrno>
#include <ctime>

namespace labmm::drivers::linux {

std::int64_t MonotonicClock::now_ns() const {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

void MonotonicClock::sleep_until_ns(std::int64_t t_ns) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(t_ns / 1'000'000'000);
  ts.tv_nsec = static_cast<long>(t_ns % 1'000'000'000);
  // Absolute: a signal or a late wake-up never shifts later frames.
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

void SpinWorkload::consume_ns(std::int64_t ns) {
  const std::int64_t until = clock_->now_ns() + ns;
  while (clock_->now_ns() < until) {
  }
}

}  // namespace labmm::drivers::linux
