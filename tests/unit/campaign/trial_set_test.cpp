// Trial seeds are SplitMix64 (checked against the reference generator's published outputs) and
// shards partition the trial set.
#include <gtest/gtest.h>

#include <set>

#include "campaign/trial_set.hpp"
#include "labmm/test/test_options.hpp"

namespace {

using namespace labmm::firmware::campaign;

TEST(TrialSet, SplitMix64MatchesTheReferenceGenerator) {
  // splitmix64.c (Vigna): state 0 gives 0xe220a8397b1dcdaf first; state 1234567 gives
  // 6457827717110365317, 3203168211198807973 (the state advances by the golden gamma).
  EXPECT_EQ(splitmix64(0), 0xE220A8397B1DCDAFULL);
  EXPECT_EQ(splitmix64(1234567), 6457827717110365317ULL);
  EXPECT_EQ(splitmix64(1234567 + 0x9E3779B97F4A7C15ULL), 3203168211198807973ULL);
}

TEST(TrialSet, TrialSeedIsTheDocumentedFormulaAndDistinct) {
  EXPECT_EQ(trial_seed(7, 0), splitmix64(7 ^ splitmix64(0)));
  std::set<std::uint64_t> seeds;
  const std::uint64_t n = labmm::test::case_count(100000);
  for (std::uint64_t i = 0; i < n; ++i) seeds.insert(trial_seed(labmm::test::seed(), i));
  EXPECT_EQ(seeds.size(), n);  // both splitmix64 steps are bijections
}

TEST(TrialSet, ShardsAreDisjointAndCoverTheTrials) {
  const std::uint64_t cases = labmm::test::case_count(300);
  for (std::uint64_t c = 0; c < cases; ++c) {
    const std::uint64_t trials = c % 37;
    const std::uint64_t count = 1 + c % 11;
    std::vector<int> hits(trials, 0);
    for (std::uint64_t i = 0; i < count; ++i) {
      const auto slice = shard_trials(trials, Shard{i, count});
      for (std::uint64_t t : slice) {
        ASSERT_LT(t, trials);
        EXPECT_TRUE((Shard{i, count}.contains(t)));
        ++hits[t];
      }
      EXPECT_LE(slice.size(), trials / count + 1);  // balanced within one
      EXPECT_GE(slice.size(), trials / count);
    }
    for (std::uint64_t t = 0; t < trials; ++t) EXPECT_EQ(hits[t], 1) << t;
  }
}

TEST(TrialSet, ParseShard) {
  std::string err;
  auto s = parse_shard("2/5", err);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->index, 2u);
  EXPECT_EQ(s->count, 5u);
  EXPECT_EQ(s->to_string(), "2/5");
  for (const char* bad : {"5/5", "0/0", "1", "/3", "1/", "-1/3", "a/b", "1/3x", " 1/3"}) {
    EXPECT_FALSE(parse_shard(bad, err)) << bad;
    EXPECT_FALSE(err.empty());
  }
}

}  // namespace
