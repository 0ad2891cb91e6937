// The selector's own code does not allocate after construction: this binary replaces the global
// operator new/delete with counting versions and counts them over sliced and whole selections
// (after one warm-up selection). NLopt is used through its C API; its C work arrays (malloc) are
// not seen here and are documented in docs/grasp.md. A control allocation proves the counter works.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <memory>
#include <new>

#include "labmm/core/robot/split_mix_rng.hpp"
#include "labmm/planners/grasp/grasp_selector.hpp"
#include "labmm/planners/grasp/table_clearance.hpp"
#include "labmm/test/test_options.hpp"

namespace {
std::atomic<bool> g_counting{false};
std::atomic<std::uint64_t> g_events{0};

void* counted_alloc(std::size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) g_events.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void counted_free(void* p) {
  if (p != nullptr && g_counting.load(std::memory_order_relaxed)) {
    g_events.fetch_add(1, std::memory_order_relaxed);
  }
  std::free(p);
}
}  // namespace

void* operator new(std::size_t n) {
  return counted_alloc(n);
}
void* operator new[](std::size_t n) {
  return counted_alloc(n);
}
void operator delete(void* p) noexcept {
  counted_free(p);
}
void operator delete[](void* p) noexcept {
  counted_free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  counted_free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  counted_free(p);
}

namespace robot = labmm::core::robot;
namespace grasp = labmm::planners::grasp;

TEST(GraspSelector, StepDoesNotAllocate) {
  const robot::ArmModel model = robot::ur5e_model();
  const robot::ArmFrames frames;
  grasp::TableClearance clearance(model, frames);
  const grasp::GraspFamily family = grasp::define_grasp(0.01, 0.05, 0.10);
  grasp::GraspSelector selector(model, frames, &clearance);
  robot::SplitMixRng rng(labmm::test::seed());
  auto request = [&](const robot::Joints* q) {
    grasp::GraspRequest r;
    r.T_base_object = robot::Pose::Identity();
    r.T_base_object.translation() =
        Eigen::Vector3d(rng.uniform(0.55, 0.75), rng.uniform(-0.3, 0.3), 0.33);
    r.families = &family;
    r.family_count = 1;
    r.q_current_rad = q;
    return r;
  };
  robot::Joints q = selector.select(request(nullptr)).score.q_rad;  // warm-up

  g_events = 0;
  g_counting = true;
  int ok = 0;
  const auto cases = labmm::test::case_count(20);
  for (std::uint64_t i = 0; i < cases; ++i) {
    grasp::GraspRequest r = request(&q);
    r.follow = (i % 2) == 1;
    if (!selector.start(r)) break;
    while (selector.step(17) == grasp::StepResult::kWorking) {
    }
    ok += selector.result().ok() ? 1 : 0;
    if (selector.result().ok()) q = selector.result().score.q_rad;
  }
  g_counting = false;
  EXPECT_EQ(g_events.load(), 0U);
  EXPECT_GT(ok, 0);

  // Control: an allocation inside the window is counted.
  g_events = 0;
  g_counting = true;
  auto p = std::make_unique<int>(3);
  g_counting = false;
  EXPECT_GT(g_events.load(), 0U);
  EXPECT_EQ(*p, 3);
}
