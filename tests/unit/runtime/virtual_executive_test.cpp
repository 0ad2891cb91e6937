// The executive in virtual time: the exact frame table, measured responses equal to the
// analysis (hand table and seeded random tables), overrun accounting and policies under injected
// overruns, logical execution time across cores, the stats topic, and wiring errors.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <tuple>
#include <vector>

#include "labmm/core/runtime/latest.hpp"
#include "labmm/core/runtime/latest_reader.hpp"
#include "labmm/core/runtime/latest_writer.hpp"
#include "labmm/core/runtime/stand_in_task.hpp"
#include "labmm/core/runtime/virtual_executive.hpp"
#include "labmm/core/runtime/wiring_error.hpp"
#include "labmm/test/test_options.hpp"

namespace rt = labmm::core::runtime;

namespace {
using P = rt::OverrunPolicy;

struct Entry {
  std::uint64_t frame;
  int id;
  std::int64_t begin_us;
  bool operator==(const Entry&) const = default;
};

// Logs (frame, id, begin time on its core's CPU clock), then takes its budget.
class RecordingTask final : public rt::CyclicTask {
 public:
  RecordingTask(int id, std::int64_t cost_us, rt::VirtualClock& cpu, std::vector<Entry>& log)
      : id_(id), cost_us_(cost_us), log_(&log), cpu_(&cpu) {}
  void step(const rt::Tick& tick) override {
    log_->push_back({tick.frame, id_, cpu_->now_ns() / 1000});
    cpu_->advance_ns(cost_us_ * 1000);
  }

 private:
  int id_;
  std::int64_t cost_us_;
  std::vector<Entry>* log_;
  rt::VirtualClock* cpu_;
};

// Same hand-worked table as task_table_test.cpp.
std::vector<rt::TaskSpec> hand_table() {
  return {{0, "A", 2000, 500, 30, 0, P::kCount},
          {1, "B", 4000, 800, 20, 0, P::kCount},
          {2, "C", 8000, 1000, 10, 0, P::kHoldSafe},
          {3, "D", 4000, 1000, 20, 1, P::kCount},
          {4, "E", 8000, 2000, 10, 1, P::kCount}};
}
}  // namespace

TEST(VirtualExecutive, ExactFrameTable) {
  const auto specs = hand_table();
  rt::TaskTable table(specs, 2000, 2);
  std::vector<Entry> log;
  log.reserve(64);
  rt::VirtualClock world;
  std::vector<std::pair<std::int64_t, std::int64_t>> steps;
  world.set_step_hook([&steps](std::int64_t from, std::int64_t to) { steps.emplace_back(from, to); });
  rt::VirtualExecutive exec(table, world);
  std::vector<RecordingTask> tasks;
  for (const auto& s : specs) tasks.emplace_back(s.id, s.budget_us, exec.cpu_clock(s.core), log);
  std::vector<rt::CyclicTask*> ptrs;
  for (auto& t : tasks) ptrs.push_back(&t);
  exec.bind_tasks(ptrs);
  exec.init_tasks();
  exec.run_frames(4);
  // Frames run in start order, core 0 first on ties; core 1's frame 1 starts at 3 ms, when E ends.
  const std::vector<Entry> expected = {
      {0, 0, 0},    {0, 1, 500},  {0, 2, 1300},  // core 0 frame 0: A B C
      {0, 3, 0},    {0, 4, 1000},                // core 1 frame 0: D E
      {1, 0, 2300},                              // core 0 frame 1 (late: C spilled over)
      {2, 0, 4000}, {2, 1, 4500},                // core 0 frame 2
      {2, 3, 4000},                              // core 1 frame 2
      {3, 0, 6000},                              // core 0 frame 3
  };
  EXPECT_EQ(log, expected);
  // The world clock was stepped forward to each frame start, never backwards.
  ASSERT_FALSE(steps.empty());
  EXPECT_EQ(steps.front().first, 0);
  for (std::size_t i = 1; i < steps.size(); ++i) EXPECT_EQ(steps[i].first, steps[i - 1].second);
  EXPECT_EQ(steps.back().second, 6'000'000);
}

TEST(VirtualExecutive, ResponsesEqualAnalysisOnRandomTables) {
  std::mt19937_64 rng(labmm::test::seed());
  const std::uint64_t cases = labmm::test::case_count(200);
  int feasible = 0;
  int refused = 0;
  for (std::uint64_t c = 0; c < cases; ++c) {
    // 2..6 tasks per core, periods 1, 2, 4 or 8 base frames (1 ms), random budgets.
    std::vector<rt::TaskSpec> specs;
    for (int core = 0; core < 2; ++core) {
      const int n = 2 + static_cast<int>(rng() % 5);
      for (int k = 0; k < n; ++k) {
        rt::TaskSpec s;
        s.id = static_cast<std::uint16_t>(specs.size());
        s.name = "t";
        s.core = core;
        s.period_us = 1000LL << (rng() % 4);
        s.budget_us = 20 + static_cast<std::int64_t>(rng() % 900);
        specs.push_back(s);
      }
    }
    for (auto& s : specs) s.priority = static_cast<int>(100000 - s.period_us * 10 - s.id);
    std::vector<rt::StandInTask> tasks;
    tasks.reserve(specs.size());
    try {
      rt::TaskTable table(specs, 1000, 2);
      ++feasible;
      rt::VirtualClock world;
      rt::VirtualExecutive exec(table, world);
      std::vector<rt::HeartbeatTopic> beats(specs.size());
      std::vector<std::unique_ptr<rt::VirtualWorkload>> loads;
      std::vector<rt::CyclicTask*> ptrs;
      for (const auto& s : specs) {
        loads.push_back(std::make_unique<rt::VirtualWorkload>(exec.cpu_clock(s.core)));
        tasks.emplace_back("t", *loads.back(), s.budget_us * 1000, beats[s.id]);
        ptrs.push_back(&tasks.back());
      }
      exec.bind_tasks(ptrs);
      exec.run_frames(table.hyperperiod_frames() *
                      static_cast<std::uint64_t>(table.walked_hyperperiods() + 1));
      for (const auto& s : specs) {
        const auto& st = exec.core(s.core).stats(s.id);
        ASSERT_EQ(st.response().max(), table.analysed_response_ns(s.id))
            << "case " << c << " task " << s.id << "\n"
            << table.describe();
      }
    } catch (const rt::WiringError& e) {
      ++refused;
      const std::string what = e.what();
      ASSERT_TRUE(what.find("infeasible") != std::string::npos) << what;
    }
  }
  // The generator makes both kinds; each branch above has been exercised.
  EXPECT_GT(feasible, 0);
  EXPECT_GT(refused, 0);
}

TEST(VirtualExecutive, OverrunsCountedAndPolicyApplied) {
  // One 2 ms task per policy on core 0 and a 4 ms task; every 10th release of each policy task
  // takes 0.9 ms instead of 0.2 (budget 0.3): an overrun, but no deadline miss.
  const std::vector<rt::TaskSpec> specs = {{0, "wheels", 2000, 300, 30, 0, P::kHoldSafe},
                                           {1, "arm", 2000, 300, 29, 0, P::kCount},
                                           {2, "slow", 4000, 500, 10, 0, P::kCount}};
  rt::TaskTable table(specs, 2000, 1);
  rt::VirtualClock world;
  rt::VirtualExecutive exec(table, world);
  rt::VirtualWorkload load(exec.cpu_clock(0));
  std::array<rt::HeartbeatTopic, 3> beats;
  rt::StandInTask wheels("wheels", load, 200'000, beats[0]);
  rt::StandInTask arm("arm", load, 200'000, beats[1]);
  rt::StandInTask slow("slow", load, 400'000, beats[2]);
  wheels.inject_overrun(10, 700'000);
  arm.inject_overrun(10, 700'000);
  const std::vector<rt::CyclicTask*> ptrs = {&wheels, &arm, &slow};
  exec.bind_tasks(ptrs);
  exec.run_frames(100);
  const auto& sw = exec.core(0).stats(0);
  const auto& sa = exec.core(0).stats(1);
  EXPECT_EQ(sw.runs(), 100U);  // an overrun never skips work
  EXPECT_EQ(sa.runs(), 100U);
  const auto ew = sw.snapshot(0, 0);
  const auto ea = sa.snapshot(1, 0);
  EXPECT_EQ(ew.overruns, 10U);
  EXPECT_EQ(ea.overruns, 10U);
  EXPECT_EQ(ew.deadline_misses, 0U);
  EXPECT_EQ(wheels.hold_safe_calls(), 10U);  // hold-safe: called once per overrun
  EXPECT_EQ(arm.hold_safe_calls(), 0U);      // count: never called
  EXPECT_EQ(ew.worst_exec_ns, 900'000);
  // The 10th-release overrun of wheels delays arm in the same frame: response 0.9 + 0.9 ms.
  EXPECT_EQ(ea.worst_response_ns, 1'800'000);
  // Frame 9 (an overrun frame, slow not due) ends at 18 + 1.8 ms = 19.8 ms: no spill, no jitter.
  EXPECT_EQ(ew.worst_release_jitter_ns, 0);

  // Now an overrun long enough to miss deadlines: arm takes 3 ms on its 50th release.
  arm.inject_overrun(50, 2'800'000);
  exec.run_frames(100);
  const auto ea2 = exec.core(0).stats(1).snapshot(1, 0);
  EXPECT_EQ(exec.core(0).stats(1).runs(), 200U);
  EXPECT_GE(ea2.deadline_misses, 1U);
  EXPECT_GT(exec.core(0).stats(0).snapshot(0, 0).worst_release_jitter_ns, 0);  // the next frame was late
}

namespace {
struct Value {
  std::uint64_t run = 0;
};
using ValueTopic = rt::Latest<Value, 4>;

// Publishes its run number every release (period 2 frames).
class WriterTask final : public rt::CyclicTask {
 public:
  explicit WriterTask(ValueTopic& t) : out_(t, "writer") {}
  void step(const rt::Tick& tick) override { out_.publish(tick, Value{tick.run}); }

 private:
  rt::LatestWriter<Value, 4> out_;
};

// Every frame, records the newest value visible at its release (or -1).
class ReaderTask final : public rt::CyclicTask {
 public:
  ReaderTask(const ValueTopic& t, std::vector<std::int64_t>& seen) : in_(t), seen_(&seen) {}
  void step(const rt::Tick& tick) override {
    Value v;
    seen_->push_back(in_.read(tick, v) ? static_cast<std::int64_t>(v.run) : -1);
  }

 private:
  rt::LatestReader<Value, 4> in_;
  std::vector<std::int64_t>* seen_;
};

std::vector<std::int64_t> run_let(int writer_core, int reader_core) {
  const std::vector<rt::TaskSpec> specs = {{0, "writer", 2000, 100, 10, writer_core, P::kCount},
                                           {1, "reader", 1000, 100, 20, reader_core, P::kCount}};
  rt::TaskTable table(specs, 1000, 2);
  ValueTopic topic("value");
  std::vector<std::int64_t> seen;
  seen.reserve(32);
  WriterTask w(topic);
  ReaderTask r(topic, seen);
  std::vector<rt::CyclicTask*> ptrs = {&w, &r};
  rt::VirtualClock world;
  rt::VirtualExecutive exec(table, world);
  exec.bind_tasks(ptrs);
  exec.run_frames(10);
  return seen;
}
}  // namespace

TEST(VirtualExecutive, LogicalExecutionTimeIndependentOfCoreOrder) {
  // The writer's run r (frame 2r) becomes visible at frame 2r + 2, whichever core runs first.
  const std::vector<std::int64_t> expected = {-1, -1, 0, 0, 1, 1, 2, 2, 3, 3};
  EXPECT_EQ(run_let(0, 1), expected);  // writer's core runs first in each frame
  EXPECT_EQ(run_let(1, 0), expected);  // reader's core runs first
  EXPECT_EQ(run_let(0, 0), expected);  // same core, reader first by priority
}

TEST(VirtualExecutive, StatsPublishedOnTopic) {
  const auto specs = hand_table();
  rt::TaskTable table(specs, 2000, 2);
  std::array<rt::HeartbeatTopic, 5> beats;
  rt::VirtualClock world;
  rt::VirtualExecutive exec(table, world, 25);
  std::vector<rt::CyclicTask*> ptrs;
  std::vector<std::unique_ptr<rt::VirtualWorkload>> loads;
  std::vector<std::unique_ptr<rt::StandInTask>> tasks;
  for (const auto& s : specs) {
    loads.push_back(std::make_unique<rt::VirtualWorkload>(exec.cpu_clock(s.core)));
    tasks.push_back(std::make_unique<rt::StandInTask>("s", *loads.back(), s.budget_us * 1000, beats[s.id]));
    ptrs.push_back(tasks.back().get());
  }
  exec.bind_tasks(ptrs);
  exec.run_frames(100);
  const auto& topic = exec.core(0).stats_topic();
  EXPECT_EQ(topic.generation(), 4U);  // every 25 frames
  rt::ExecStatsMsg m;
  ASSERT_NE(topic.read(m).generation, 0U);
  EXPECT_EQ(m.core, 0);
  EXPECT_EQ(m.frame, 99U);
  ASSERT_EQ(m.task_count, 3);
  EXPECT_EQ(m.tasks[0].id, 0);
  EXPECT_EQ(m.tasks[0].runs, 100U);
  EXPECT_EQ(m.tasks[2].runs, 25U);
  EXPECT_EQ(m.tasks[0].worst_response_ns, 800'000);
  EXPECT_EQ(m.tasks[0].analysed_response_ns, 800'000);
  EXPECT_EQ(m.tasks[0].worst_start_gap_ns, 2'300'000);  // 2.3 ms after the spill-over, then back
  // The heartbeat of C (8 ms) published in frame 96 is visible from frame 100.
  rt::HeartbeatMsg hb;
  EXPECT_EQ(beats[2].read_as_of(99, hb).generation, 24U);
  EXPECT_EQ(beats[2].read_as_of(100, hb).generation, 25U);
}

TEST(VirtualExecutive, UnboundTaskRefused) {
  const auto specs = hand_table();
  rt::TaskTable table(specs, 2000, 2);
  std::vector<rt::CyclicTask*> ptrs(5, nullptr);
  rt::VirtualClock world;
  try {
    rt::VirtualExecutive exec(table, world);
    exec.bind_tasks(ptrs);
    FAIL() << "an executive with unbound tasks was built";
  } catch (const rt::WiringError& e) {
    EXPECT_NE(std::string(e.what()).find("'A'"), std::string::npos) << e.what();
  }
}
