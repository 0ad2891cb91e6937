// Ring<T, N>: full and empty, FIFO order across wrap-around against a model, single-claim wiring,
// and a two-thread hammer (run under TSan in the sanitizer tree).
#include <gtest/gtest.h>

#include <cstdint>
#include <deque>
#include <random>
#include <thread>

#include "labmm/core/runtime/ring.hpp"
#include "labmm/test/test_options.hpp"

namespace rt = labmm::core::runtime;

TEST(Ring, EmptyAndFull) {
  rt::Ring<int, 4> ring;
  int v = -1;
  EXPECT_FALSE(ring.try_pop(v));
  EXPECT_EQ(v, -1);
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(ring.try_push(i));
  EXPECT_FALSE(ring.try_push(99));  // full: refused, nothing overwritten
  EXPECT_EQ(ring.size_approx(), 4U);
  for (int i = 0; i < 4; ++i) {
    ASSERT_TRUE(ring.try_pop(v));
    EXPECT_EQ(v, i);
  }
  EXPECT_FALSE(ring.try_pop(v));
  EXPECT_EQ(ring.size_approx(), 0U);
}

TEST(Ring, WrapAroundMatchesModel) {
  // Random bursts of pushes and pops, many times round the 8 slots, against std::deque.
  rt::Ring<std::uint32_t, 8> ring;
  std::deque<std::uint32_t> model;
  std::mt19937_64 rng(labmm::test::seed());
  std::uint32_t next = 0;
  const std::uint64_t steps = labmm::test::case_count(100000) / 10;
  for (std::uint64_t s = 0; s < steps; ++s) {
    const bool push = (rng() & 1U) != 0;
    const int burst = static_cast<int>(rng() % 11);
    for (int b = 0; b < burst; ++b) {
      if (push) {
        const bool ok = ring.try_push(next);
        ASSERT_EQ(ok, model.size() < 8);
        if (ok) model.push_back(next);
        ++next;
      } else {
        std::uint32_t v = 0;
        const bool ok = ring.try_pop(v);
        ASSERT_EQ(ok, !model.empty());
        if (ok) {
          ASSERT_EQ(v, model.front());
          model.pop_front();
        }
      }
    }
    ASSERT_EQ(ring.size_approx(), model.size());
  }
  EXPECT_GT(next, 8U * 100U);  // it really went round many times
}

TEST(Ring, OneWriterOneReader) {
  rt::Ring<int, 2> ring("can_rx");
  ring.claim_writer("can_drain");
  ring.claim_reader("wheels");
  try {
    ring.claim_writer("arm");
    FAIL() << "a second writer was accepted";
  } catch (const rt::WiringError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("can_rx"), std::string::npos) << what;
    EXPECT_NE(what.find("can_drain"), std::string::npos) << what;
    EXPECT_NE(what.find("arm"), std::string::npos) << what;
  }
  EXPECT_THROW(ring.claim_reader("mission"), rt::WiringError);
  EXPECT_STREQ(ring.writer(), "can_drain");
}

namespace {
struct Item {
  std::uint64_t seq = 0;
  std::uint64_t check = 0;  // a function of seq: a torn or stale slot shows up
};
constexpr std::uint64_t kMix = 0x9E3779B97F4A7C15ULL;
}  // namespace

TEST(Ring, TwoThreadHammer) {
  const std::uint64_t n = labmm::test::case_count(200000);
  static rt::Ring<Item, 64> ring;  // static: 64 cache-line-aligned slots, off the test's stack
  std::thread producer([n] {
    for (std::uint64_t i = 0; i < n;) {
      if (ring.try_push(Item{i, i * kMix})) {
        ++i;
      } else {
        std::this_thread::yield();
      }
    }
  });
  std::uint64_t expected = 0;
  std::uint64_t bad = 0;
  while (expected < n) {
    Item it;
    if (!ring.try_pop(it)) {
      std::this_thread::yield();
      continue;
    }
    if (it.seq != expected || it.check != it.seq * kMix) ++bad;
    expected = it.seq + 1;
  }
  producer.join();
  EXPECT_EQ(bad, 0U);
  EXPECT_EQ(expected, n);
  Item rest;
  EXPECT_FALSE(ring.try_pop(rest));
}
