// LogHistogram: bucket edges are consistent and percentiles are within its 1/32 resolution of
// the exact order statistic, on seeded random data spanning many octaves.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <random>
#include <vector>

#include "labmm/core/runtime/log_histogram.hpp"
#include "labmm/test/test_options.hpp"

namespace rt = labmm::core::runtime;

TEST(LogHistogram, EdgesAreConsistent) {
  for (std::size_t i = 0; i + 1 < rt::LogHistogram::kBuckets; ++i) {
    const std::int64_t up = rt::LogHistogram::upper_edge(i);
    ASSERT_EQ(rt::LogHistogram::index_of(up), i) << i;
    ASSERT_EQ(rt::LogHistogram::index_of(up + 1), i + 1) << i;
  }
}

TEST(LogHistogram, PercentilesWithinResolution) {
  std::mt19937_64 rng(labmm::test::seed());
  const std::uint64_t cases = labmm::test::case_count(300);
  for (std::uint64_t c = 0; c < cases; ++c) {
    rt::LogHistogram h;
    std::vector<std::int64_t> v(1 + rng() % 2000);
    for (auto& x : v) x = static_cast<std::int64_t>(rng() >> (24 + rng() % 38));  // 0 .. 2^40
    for (auto x : v) h.add(x);
    std::sort(v.begin(), v.end());
    for (double q : {0.5, 0.9, 0.99, 0.999, 1.0}) {
      std::size_t rank = static_cast<std::size_t>(q * static_cast<double>(v.size()));
      if (static_cast<double>(rank) < q * static_cast<double>(v.size())) ++rank;
      const std::int64_t exact = v[std::max<std::size_t>(rank, 1) - 1];
      const std::int64_t got = h.percentile(q);
      ASSERT_GE(got, exact) << "case " << c << " q " << q;
      ASSERT_LE(static_cast<double>(got - exact), static_cast<double>(exact) / 32.0 + 1.0)
          << "case " << c << " q " << q;
    }
    ASSERT_EQ(h.percentile(1.0), v.back());
    ASSERT_EQ(h.max(), v.back());
  }
}
