// The timing tests' excuse is proportional to what the bare sleeper measured: a clean platform
// excuses nothing, a platform that missed excuses k times its misses and no more, and a start
// gap is judged against the sleeper's worst wake-up.
#include <gtest/gtest.h>

#include "labmm/test/timing_excuse.hpp"

using labmm::test::TimingExcuse;
using labmm::test::WakeupProbeResult;

namespace {
WakeupProbeResult probe(std::uint64_t late, std::uint64_t wakeups, std::int64_t worst_ns) {
  WakeupProbeResult r;
  r.late = late;
  r.wakeups = wakeups;
  r.worst_ns = worst_ns;
  return r;
}
}  // namespace

TEST(TimingExcuse, ACleanPlatformExcusesNothing) {
  const auto clean = probe(0, 10000, 200'000);
  EXPECT_DOUBLE_EQ(TimingExcuse::miss_bound(0.005, clean), 0.005);
  EXPECT_EQ(TimingExcuse::gap_bound_ns(50'000'000, 1'000'000, clean), 50'000'000);
}

TEST(TimingExcuse, AMissingPlatformExcusesInProportionOnly) {
  // The sleeper missed 1 %: the executive may miss up to 0.5 % + 3 %, not 100 %.
  const auto stalled = probe(100, 10000, 101'000'000);
  EXPECT_NEAR(TimingExcuse::miss_bound(0.005, stalled), 0.035, 1e-12);
  EXPECT_GT(0.5, TimingExcuse::miss_bound(0.005, stalled));
  // A 101 ms stall seen by the sleeper excuses a 203 ms gap, not an unbounded one.
  EXPECT_EQ(TimingExcuse::gap_bound_ns(50'000'000, 1'000'000, stalled), 203'000'000);
}
