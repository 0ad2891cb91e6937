// Proof that the cyclic path does not allocate: this binary links the shared counting allocator
// (every form of the global operator new and delete, over-aligned ones included), wires a
// two-core system (stand-in tasks, a Ring between two tasks on different cores, Latest topics
// read with LET, the stats topic), then counts every allocation and free during a long
// virtual-time run. The count must be zero. A control checks
// that the counter does see an allocation made inside the window, so the test can fail.
#include <gtest/gtest.h>

#include <cstdint>
#include <memory>
#include <vector>

#include "labmm/core/runtime/latest_reader.hpp"
#include "labmm/core/runtime/ring.hpp"
#include "labmm/core/runtime/stand_in_task.hpp"
#include "labmm/core/runtime/virtual_executive.hpp"
#include "labmm/test/counting_allocator.hpp"
#include "labmm/test/test_options.hpp"

namespace {
// Allocations plus frees (the shared counting allocator, labmm_test_counting_allocator).
std::int64_t events() {
  return labmm::test::allocation_count() + labmm::test::deallocation_count();
}
// The control allocations escape through here, so the compiler cannot drop a new/delete pair.
void* volatile g_sink = nullptr;
}  // namespace

namespace rt = labmm::core::runtime;

namespace {
struct Frame {
  std::uint64_t frame = 0;
  double payload[6] = {};
};
using FrameRing = rt::Ring<Frame, 16>;

// A camera-like producer on core 0 and a perception-like consumer on core 1, joined by a ring;
// the consumer also reads a stand-in's heartbeat with LET. Exercises every topic kind in step().
class ProducerTask final : public rt::CyclicTask {
 public:
  explicit ProducerTask(FrameRing& r) : out_(&r) { r.claim_writer("camera"); }
  void step(const rt::Tick& tick) override {
    Frame f;
    f.frame = tick.frame;
    if (!out_->try_push(f)) ++dropped_;
  }
  std::uint64_t dropped_ = 0;

 private:
  FrameRing* out_;
};

class ConsumerTask final : public rt::CyclicTask {
 public:
  ConsumerTask(FrameRing& r, const rt::HeartbeatTopic& hb) : in_(&r), hb_(hb) {
    r.claim_reader("perception");
  }
  void step(const rt::Tick& tick) override {
    Frame f;
    while (in_->try_pop(f)) ++frames_;
    rt::HeartbeatMsg m;
    if (hb_.read(tick, m)) ++beats_;
  }
  std::uint64_t frames_ = 0;
  std::uint64_t beats_ = 0;

 private:
  FrameRing* in_;
  rt::LatestReader<rt::HeartbeatMsg, 4> hb_;
};
}  // namespace

TEST(NoAllocation, CountingAllocatorSeesAnAllocation) {
  const std::int64_t before = events();
  auto p = std::make_unique<int>(3);
  g_sink = p.get();
  const std::int64_t after_new = events();
  p.reset();
  EXPECT_EQ(after_new - before, 1);
  EXPECT_EQ(events() - after_new, 1);
  // Over-aligned types go through the aligned forms: counted too.
  struct alignas(64) Wide {
    double v[8];
  };
  const std::int64_t before_aligned = events();
  auto w = std::make_unique<Wide>();
  g_sink = w.get();
  w.reset();
  EXPECT_EQ(events() - before_aligned, 2);
}

TEST(NoAllocation, LongVirtualRunAllocatesNothing) {
  using P = rt::OverrunPolicy;
  const std::vector<rt::TaskSpec> specs = {{0, "arm", 2000, 300, 40, 0, P::kCount},
                                           {1, "camera", 4000, 100, 30, 0, P::kCount},
                                           {2, "wheels", 20000, 300, 20, 0, P::kHoldSafe},
                                           {3, "perception", 10000, 3000, 40, 1, P::kCount},
                                           {4, "planning", 20000, 6000, 30, 1, P::kCount},
                                           {5, "mission", 100000, 1000, 20, 1, P::kCount}};
  rt::TaskTable table(specs, 2000, 2);
  rt::VirtualClock world;
  std::uint64_t physics_steps = 0;
  world.set_step_hook([&physics_steps](std::int64_t, std::int64_t) { ++physics_steps; });
  rt::VirtualExecutive exec(table, world, 50);
  rt::VirtualWorkload core0(exec.cpu_clock(0));
  rt::VirtualWorkload core1(exec.cpu_clock(1));
  std::array<rt::HeartbeatTopic, 6> beats;
  FrameRing ring("camera_frames");
  rt::StandInTask arm("arm", core0, 200'000, beats[0]);
  ProducerTask camera(ring);
  rt::StandInTask wheels("wheels", core0, 250'000, beats[2]);
  wheels.inject_overrun(7, 200'000);  // the hold-safe path runs too
  ConsumerTask perception(ring, beats[0]);
  rt::StandInTask planning("planning", core1, 5'000'000, beats[4]);
  rt::StandInTask mission("mission", core1, 800'000, beats[5]);
  const std::vector<rt::CyclicTask*> ptrs = {&arm,        &camera,   &wheels,
                                             &perception, &planning, &mission};
  exec.bind_tasks(ptrs);
  exec.init_tasks();
  exec.run_frames(100);  // warm-up outside the window (nothing should need it; it is cheap)

  const std::uint64_t frames = labmm::test::case_count(200000);
  const std::int64_t before = events();
  exec.run_frames(frames);
  const std::int64_t during = events() - before;

  EXPECT_EQ(during, 0) << "allocations or frees inside the cyclic path";
  // The run really happened and exercised every path.
  EXPECT_EQ(exec.core(0).stats(0).runs(), frames + 100);
  EXPECT_GT(perception.frames_, frames / 4);
  EXPECT_GT(perception.beats_, 0U);
  EXPECT_GT(wheels.hold_safe_calls(), 0U);
  EXPECT_GT(exec.core(1).stats_topic().generation(), 0U);
  EXPECT_GT(physics_steps, frames / 2);
}
