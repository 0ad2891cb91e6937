// A Bullet sub-step allocates nothing once the world has warmed up: neither through the global
// operator new (labmm's code) nor through Bullet's own allocator (btAlignedAlloc goes to malloc;
// the counter sees malloc too, and this test also routes Bullet's through its own counter).
// Checked on both paths: free motion (kinematic, collision detection only) and every step solved.
// Frees: at most the two of a compound pair leaving the broadphase (see the check).
#include <array>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include <LinearMath/btAlignedAllocator.h>
#include <gtest/gtest.h>

#include "labmm/drivers/sim/world/bullet_physics.hpp"
#include "labmm/test/counting_allocator.hpp"

namespace {

namespace sw = labmm::drivers::sim::world;

std::atomic<std::int64_t> bullet_allocations{0};
std::atomic<std::int64_t> bullet_frees{0};

void* counting_bt_alloc(std::size_t size) {
  bullet_allocations.fetch_add(1, std::memory_order_relaxed);
  return std::malloc(size);  // NOLINT(cppcoreguidelines-no-malloc): Bullet's own interface
}

void counting_bt_free(void* p) {
  if (p != nullptr) bullet_frees.fetch_add(1, std::memory_order_relaxed);
  std::free(p);  // NOLINT(cppcoreguidelines-no-malloc)
}

struct Counts {
  std::int64_t news = 0;
  std::int64_t deletes = 0;
  std::int64_t bullet = 0;
  std::int64_t bullet_frees = 0;
  std::int64_t c_allocations = 0;  // the C allocator's share of news (Bullet's among them)
  std::int64_t c_frees = 0;
};

Counts now() {
  return {labmm::test::allocation_count(),   labmm::test::deallocation_count(),
          bullet_allocations.load(),         bullet_frees.load(),
          labmm::test::c_allocation_count(), labmm::test::c_deallocation_count()};
}

// Runs `steps` sub-steps of the arm waving in free space with the hand closing, from step `k0`.
void run(sw::BulletPhysics& physics, int k0, int steps) {
  labmm::drivers::sim::Joints q{};
  labmm::drivers::sim::Joints qd{};
  sw::Actuation a;
  a.grip_force_n = 40.0;
  a.finger_speed_mps = 0.1;
  for (int k = k0; k < k0 + steps; ++k) {
    const double t = k * 1e-3;
    a.finger_opening_m = 0.05 - 0.01 * std::abs(std::sin(t));
    a.finger_target_m = a.finger_opening_m;
    if (k % 2 == 0) {
      labmm::drivers::sim::Joints cmd{};
      for (std::size_t j = 0; j < 6; ++j) {
        cmd[j] = 0.3 * std::sin(2.0 * t + static_cast<double>(j));
      }
      physics.step(cmd, 0.002, q, qd);
    }
    physics.advance(static_cast<std::int64_t>(k) * 1'000'000LL, 0.001, a);
    (void)physics.truth();
  }
}

void expect_no_allocation(bool kinematic_free_motion) {
  btAlignedAllocSetCustom(counting_bt_alloc, counting_bt_free);
  sw::Scenario s;
  const sw::CellGeometry g(s);
  sw::BulletPhysics physics(s, g, {},
                            sw::BulletOptions{.kinematic_free_motion = kinematic_free_motion});
  const Counts build = now();
  run(physics, 0, 200);  // warm-up: solver pools and manifolds reach their size
  const Counts before = now();
  run(physics, 200, 2000);
  const Counts after = now();
  EXPECT_GT(build.bullet, 0) << "Bullet's allocations are not counted: the test is blind";
  EXPECT_EQ(after.news - before.news, 0);
  EXPECT_EQ(after.bullet - before.bullet, 0);
  // Frees: now that the counter sees the C allocator (Bullet's btAlignedFree goes to free), two
  // show in this window on both paths, and none through operator delete: a compound shape's
  // broadphase pair separates and btCompoundCollisionAlgorithm's destructor frees its child
  // algorithms' array (seen with a breakpoint; docs/sim.md). They are bounded, not excused: more
  // frees, or any through operator delete, fail.
  EXPECT_EQ((after.deletes - before.deletes) - (after.c_frees - before.c_frees), 0);
  EXPECT_EQ((after.c_frees - before.c_frees) - (after.bullet_frees - before.bullet_frees), 0)
      << "frees through the C allocator that are not Bullet's";
  EXPECT_LE(after.bullet_frees - before.bullet_frees, 2);
  std::printf(
      "window: %lld allocations, %lld frees (C allocator %lld / %lld; Bullet %lld / %lld)\n",
      static_cast<long long>(after.news - before.news),
      static_cast<long long>(after.deletes - before.deletes),
      static_cast<long long>(after.c_allocations - before.c_allocations),
      static_cast<long long>(after.c_frees - before.c_frees),
      static_cast<long long>(after.bullet - before.bullet),
      static_cast<long long>(after.bullet_frees - before.bullet_frees));
  if (kinematic_free_motion) {
    EXPECT_GE(physics.kinematic_steps(), 2000U);
  } else {
    EXPECT_EQ(physics.kinematic_steps(), 0U);
  }
}

TEST(BulletStep, FreeMotionAllocatesNothing) {
  expect_no_allocation(true);
}

TEST(BulletStep, SolvedStepsAllocateNothing) {
  expect_no_allocation(false);
}

}  // namespace
