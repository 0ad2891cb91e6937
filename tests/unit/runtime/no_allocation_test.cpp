// Proof that the cyclic path does not allocate: this binary replaces the global operator new and
// delete with counting versions, wires a two-core system (stand-in tasks, a Ring between two
// tasks on different cores, Latest topics read with LET, the stats topic), then counts every
// allocation and free during a long virtual-time run. The count must be zero. A control checks
// that the counter does see an allocation made inside the window, so the test can fail.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <memory>
#include <new>
#include <vector>

#include "labmm/core/runtime/latest_reader.hpp"
#include "labmm/core/runtime/ring.hpp"
#include "labmm/core/runtime/stand_in_task.hpp"
#include "labmm/core/runtime/virtual_executive.hpp"
#include "labmm/test/test_options.hpp"

namespace {
std::atomic<bool> g_counting{false};
std::atomic<std::uint64_t> g_events{0};

void* counted_alloc(std::size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) g_events.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* counted_alloc_aligned(std::size_t n, std::align_val_t a) {
  if (g_counting.load(std::memory_order_relaxed)) g_events.fetch_add(1, std::memory_order_relaxed);
  const auto al = static_cast<std::size_t>(a);
  if (void* p = std::aligned_alloc(al, (n + al - 1) / al * al)) return p;
  throw std::bad_alloc();
}
void counted_free(void* p) {
  if (p != nullptr && g_counting.load(std::memory_order_relaxed)) {
    g_events.fetch_add(1, std::memory_order_relaxed);
  }
  std::free(p);
}
}  // namespace

void* operator new(std::size_t n) { return counted_alloc(n); }
void* operator new[](std::size_t n) { return counted_alloc(n); }
void* operator new(std::size_t n, std::align_val_t a) { return counted_alloc_aligned(n, a); }
void* operator new[](std::size_t n, std::align_val_t a) { return counted_alloc_aligned(n, a); }
void operator delete(void* p) noexcept { counted_free(p); }
void operator delete[](void* p) noexcept { counted_free(p); }
void operator delete(void* p, std::size_t) noexcept { counted_free(p); }
void operator delete[](void* p, std::size_t) noexcept { counted_free(p); }
void operator delete(void* p, std::align_val_t) noexcept { counted_free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { counted_free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { counted_free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { counted_free(p); }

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
  ConsumerTask(FrameRing& r, const rt::HeartbeatTopic& hb) : in_(&r), hb_(hb) { r.claim_reader("perception"); }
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
  g_events = 0;
  g_counting = true;
  auto p = std::make_unique<int>(3);
  g_counting = false;
  EXPECT_EQ(*p, 3);
  EXPECT_EQ(g_events.load(), 1U);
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
  const std::vector<rt::CyclicTask*> ptrs = {&arm, &camera, &wheels, &perception, &planning, &mission};
  exec.bind_tasks(ptrs);
  exec.init_tasks();
  exec.run_frames(100);  // warm-up outside the window (nothing should need it; it is cheap)

  const std::uint64_t frames = labmm::test::case_count(200000);
  g_events = 0;
  g_counting = true;
  exec.run_frames(frames);
  g_counting = false;

  EXPECT_EQ(g_events.load(), 0U) << "allocations or frees inside the cyclic path";
  // The run really happened and exercised every path.
  EXPECT_EQ(exec.core(0).stats(0).runs(), frames + 100);
  EXPECT_GT(perception.frames_, frames / 4);
  EXPECT_GT(perception.beats_, 0U);
  EXPECT_GT(wheels.hold_safe_calls(), 0U);
  EXPECT_GT(exec.core(1).stats_topic().generation(), 0U);
  EXPECT_GT(physics_steps, frames / 2);
}
