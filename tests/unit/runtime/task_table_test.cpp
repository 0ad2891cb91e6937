// TaskTable: the checks a malformed table fails (each error names the task), and the exact
// analysis on a table worked out by hand, including blocking by lower-priority spill-over.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "labmm/core/runtime/task_table.hpp"
#include "labmm/core/runtime/wiring_error.hpp"

namespace rt = labmm::core::runtime;

namespace {
using P = rt::OverrunPolicy;

// Core 0: A 2 ms/0.5, B 4 ms/0.8, C 8 ms/1.0 on a 2 ms base frame. Walk of one hyperperiod:
//   f0 @0:   A 0-0.5, B 0.5-1.3, C 1.3-2.3       (C spills 0.3 ms into frame 1)
//   f1 @2:   starts 2.3: A 2.3-2.8               -> A's worst response 0.8 ms (blocked by C)
//   f2 @4:   A 4-4.5, B 4.5-5.3
//   f3 @6:   A 6-6.5
// So worst responses A 0.8, B 1.3, C 2.3 ms.
std::vector<rt::TaskSpec> hand_table(std::int64_t c_budget_us = 1000) {
  return {{0, "A", 2000, 500, 30, 0, P::kCount},
          {1, "B", 4000, 800, 20, 0, P::kCount},
          {2, "C", 8000, c_budget_us, 10, 0, P::kHoldSafe},
          {3, "D", 4000, 1000, 20, 1, P::kCount},
          {4, "E", 8000, 2000, 10, 1, P::kCount}};
}

std::string error_of(const std::vector<rt::TaskSpec>& t, std::int64_t base_us = 2000, int cores = 2) {
  try {
    rt::TaskTable table(t, base_us, cores);
  } catch (const rt::WiringError& e) {
    return e.what();
  }
  return "";
}

void expect_contains(const std::string& what, const std::string& part) {
  EXPECT_NE(what.find(part), std::string::npos) << "'" << part << "' not in: " << what;
}
}  // namespace

TEST(TaskTable, HandWorkedAnalysis) {
  const auto specs = hand_table();
  rt::TaskTable t(specs, 2000, 2);
  EXPECT_EQ(t.hyperperiod_frames(), 4U);
  EXPECT_EQ(t.analysed_response_ns(0), 800'000);
  EXPECT_EQ(t.analysed_response_ns(1), 1'300'000);
  EXPECT_EQ(t.analysed_response_ns(2), 2'300'000);
  // Core 1: f0 D 0-1, E 1-3; f2 D 4-5.
  EXPECT_EQ(t.analysed_response_ns(3), 1'000'000);
  EXPECT_EQ(t.analysed_response_ns(4), 3'000'000);
  EXPECT_DOUBLE_EQ(t.utilisation(0), 0.25 + 0.2 + 0.125);
  ASSERT_EQ(t.core_order(0).size(), 3U);
  EXPECT_EQ(t.core_order(0)[0], 0);
  EXPECT_EQ(t.core_order(0)[2], 2);
  EXPECT_TRUE(t.due(1, 4));
  EXPECT_FALSE(t.due(1, 5));
  expect_contains(t.describe(), "hold-safe");
}

TEST(TaskTable, InfeasibleRefusedNamingTaskAndResponse) {
  // C at 3 ms: utilisation 0.825, but C now spills 2.3 ms into frame 1, so A (released at 2 ms)
  // completes at 4.8 ms: a response of 2.8 ms over its 2 ms deadline.
  const std::string what = error_of(hand_table(3000));
  expect_contains(what, "infeasible");
  expect_contains(what, "'A'");
  expect_contains(what, "2.800 ms");
}

TEST(TaskTable, OverloadRefused) {
  const std::string what = error_of(hand_table(7000));  // utilisation 1.325
  expect_contains(what, "overloaded");
  expect_contains(what, "'C'");
}

TEST(TaskTable, MalformedTablesRefused) {
  auto t = hand_table();
  t[1].period_us = 6000;  // 6 vs 2, 4 and 8 ms: fine, the hyperperiod becomes 24 ms
  t[3].period_us = 6000;
  {
    rt::TaskTable ok(t, 2000, 2);
    EXPECT_EQ(ok.hyperperiod_frames(), 12U);
  }
  t[1].period_us = 2000 * 4999;  // lcm with 4 frames is far beyond the 5000-frame limit
  expect_contains(error_of(t), "least common multiple");

  t = hand_table();
  t[1].period_us = 3000;  // not a multiple of 2 ms
  expect_contains(error_of(t), "'B'");
  expect_contains(error_of(t), "base frame");

  t = hand_table();
  t[1].priority = 30;  // same as A on core 0
  expect_contains(error_of(t), "share priority");

  t = hand_table();
  t[3].priority = 30;  // same as A but on core 1: fine
  EXPECT_EQ(error_of(t), "");

  t = hand_table();
  t[0].priority = 5;  // the 2 ms task below the 8 ms one
  expect_contains(error_of(t), "rate-monotonic");

  t = hand_table();
  t[4].core = 2;
  expect_contains(error_of(t), "core out of range");

  t = hand_table();
  t[4].id = 3;  // duplicate id
  expect_contains(error_of(t), "unique");

  t = hand_table();
  t[2].budget_us = 0;
  expect_contains(error_of(t), "budget");

  expect_contains(error_of({}), "no tasks");
  expect_contains(error_of(hand_table(), 0), "base frame");
}
