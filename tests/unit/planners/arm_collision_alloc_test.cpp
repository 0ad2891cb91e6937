// Does a collision query allocate? The planner calls is_valid() thousands of times per plan, from
// a cyclic task in slices, so it must not touch the heap. clearance() and report() measure
// distances, and FCL's capsule-to-mesh distance fits a bounding volume to the capsule with a
// std::vector on every call (two heap calls per capsule-mesh pair, FCL 0.7); that is bounded here
// so a regression (libccd's solver made ~300 per query) shows. This counts global operator
// new/delete across seeded random queries in the lab scene (boxes and the flask's mesh).
#include <gtest/gtest.h>

#include <cstdio>

#include "labmm/planners/collision/arm_collision_checker.hpp"
#include "labmm/planners/collision/robot_link_frames.hpp"
#include "labmm/planners/motion/rng.hpp"
#include "labmm/test/counting_allocator.hpp"
#include "labmm/test/test_options.hpp"

namespace col = labmm::planners::collision;

namespace {

struct Counts {
  std::int64_t news = 0;
  std::int64_t deletes = 0;
};

template <typename Query>
Counts count_over_random_queries(Query&& query, int cases) {
  labmm::planners::motion::Rng rng(labmm::test::seed());
  col::JointVector q;
  for (int j = 0; j < 6; ++j) q[j] = rng.uniform(-3.1416, 3.1416);
  query(q);  // warm-up: anything sized lazily on the first call
  const std::int64_t n0 = labmm::test::allocation_count();
  const std::int64_t d0 = labmm::test::deallocation_count();
  for (int k = 0; k < cases; ++k) {
    for (int j = 0; j < 6; ++j) q[j] = rng.uniform(-3.1416, 3.1416);
    query(q);
  }
  return {labmm::test::allocation_count() - n0, labmm::test::deallocation_count() - d0};
}

}  // namespace

TEST(ArmCollisionAlloc, QueriesDoNotTouchTheHeap) {
  const col::Scene scene = col::default_lab_scene();
  const col::CollisionWorld world{scene};
  std::int64_t meshes = 0;
  for (const col::SceneObject& o : scene.objects) meshes += o.kind == col::SceneObject::Kind::kMesh;
  ASSERT_GT(meshes, 0);  // the lab scene's flask: the FCL path is measured
  const col::ArmCapsuleModel model = col::ArmCapsuleModel::ur5e();
  const col::RobotLinkFrames frames{labmm::core::robot::ur5e_model()};
  col::ArmCollisionChecker checker{world, model, frames};
  const int cases = labmm::test::case_count(300);
  int valid = 0;
  const Counts v = count_over_random_queries(
      [&](const col::JointVector& q) { valid += checker.is_valid(q); }, cases);
  const Counts c = count_over_random_queries(
      [&](const col::JointVector& q) { (void)checker.clearance(q); }, cases);
  const Counts r =
      count_over_random_queries([&](const col::JointVector& q) { (void)checker.report(q); }, cases);
  std::printf(
      "%d queries each (%d valid): is_valid %lld/%lld, clearance %lld/%lld, report %lld/%lld "
      "new/delete\n",
      cases, valid, static_cast<long long>(v.news), static_cast<long long>(v.deletes),
      static_cast<long long>(c.news), static_cast<long long>(c.deletes),
      static_cast<long long>(r.news), static_cast<long long>(r.deletes));
  EXPECT_GT(valid, 0);          // the random set reaches both outcomes,
  EXPECT_LT(valid, cases + 1);  // so both code paths are measured
  EXPECT_EQ(v.news, 0);
  EXPECT_EQ(v.deletes, 0);
  const std::int64_t per_query_bound = 2 * model.capsule_count() * meshes;
  EXPECT_LE(c.news, per_query_bound * cases);
  EXPECT_EQ(c.deletes, c.news);  // nothing kept between queries
  EXPECT_LE(r.news, per_query_bound * cases);
  EXPECT_EQ(r.deletes, r.news);
}
