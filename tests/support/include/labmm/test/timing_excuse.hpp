#pragma once
// TimingExcuse: how far a timing test's bound stretches for what the platform itself did, measured
// by the bare sleeper (platform_wakeup_probe.hpp) around the attempt. The excuse is proportional:
// a host that woke the bare sleeper late in r of its periods may cost the code under test up to
// kMissFactor × r more misses than its own bound, never more; and a start gap may reach the
// longest wake-up delay the probe saw (twice it, plus a period), never more. A probe that kept
// time excuses nothing (the bound is the strict one plus kMissFactor × ~0), so a bug that makes
// the code late cannot excuse itself, and no load average is consulted before the probe.
#include <algorithm>
#include <cstdint>

#include "labmm/test/platform_wakeup_probe.hpp"

namespace labmm::test {

struct TimingExcuse {
  // The code under test sleeps, wakes and runs like the bare sleeper plus its own work, so a stall
  // that made the sleeper late makes it late too; the factor covers stalls that fall unevenly
  // between the probe's windows and the attempt's.
  static constexpr double kMissFactor = 3.0;
  static constexpr double kGapFactor = 2.0;

  // The miss-ratio bound for an attempt: the strict bound (the margin) plus k × the probe's.
  static double miss_bound(double strict_ratio, const WakeupProbeResult& platform) {
    return strict_ratio + kMissFactor * platform.late_ratio();
  }

  // The start-gap bound: the strict one, or the probe's worst wake-up delay (k ×) plus a period.
  static std::int64_t gap_bound_ns(std::int64_t strict_ns, std::int64_t period_ns,
                                   const WakeupProbeResult& platform) {
    return std::max(strict_ns,
                    static_cast<std::int64_t>(kGapFactor * platform.worst_ns) + period_ns);
  }
};

}  // namespace labmm::test
