// Exact primitive distances against brute force, and FCL (boolean, GJK/libccd) as a cross-check.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "labmm/planners/collision/collision_world.hpp"
#include "labmm/planners/collision/fcl_reference.hpp"
#include "labmm/planners/collision/primitive_distance.hpp"
#include "labmm/planners/motion/rng.hpp"
#include "labmm/test/test_options.hpp"

namespace col = labmm::planners::collision;
using Eigen::Vector3d;
using labmm::planners::motion::Rng;

namespace {

Vector3d random_point(Rng& rng, double r) {
  return {rng.uniform(-r, r), rng.uniform(-r, r), rng.uniform(-r, r)};
}

Eigen::Isometry3d random_pose(Rng& rng) {
  Eigen::Quaterniond q(rng.normal(), rng.normal(), rng.normal(), rng.normal());
  q.normalize();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = q.toRotationMatrix();
  T.translation() = random_point(rng, 0.3);
  return T;
}

// Brute force: the segment sampled densely, then refined by golden-section search around the
// best sample (the distance along a segment to a convex set is convex).
template <class F>
double brute_min(F f) {
  constexpr int kN = 400;
  double best = 1e300;
  int best_i = 0;
  for (int i = 0; i <= kN; ++i) {
    const double d = f(static_cast<double>(i) / kN);
    if (d < best) {
      best = d;
      best_i = i;
    }
  }
  double lo = std::max(0.0, (best_i - 1.0) / kN);
  double hi = std::min(1.0, (best_i + 1.0) / kN);
  for (int it = 0; it < 80; ++it) {
    const double m1 = lo + (hi - lo) * 0.381966;
    const double m2 = lo + (hi - lo) * 0.618034;
    if (f(m1) < f(m2)) {
      hi = m2;
    } else {
      lo = m1;
    }
  }
  return std::min(best, f(0.5 * (lo + hi)));
}

}  // namespace

TEST(SegmentSegmentDistance, MatchesBruteForce) {
  Rng rng(labmm::test::seed());
  const auto cases = labmm::test::case_count(2000);
  for (std::uint64_t c = 0; c < cases; ++c) {
    const Vector3d p0 = random_point(rng, 1.0);
    // Some degenerate (point) and parallel segments on purpose.
    const Vector3d p1 = c % 17 == 0 ? p0 : Vector3d(random_point(rng, 1.0));
    const Vector3d q0 = random_point(rng, 1.0);
    const Vector3d q1 = c % 13 == 0 ? Vector3d(q0 + (p1 - p0) * 0.7) : random_point(rng, 1.0);
    const double exact = col::segment_segment_distance(p0, p1, q0, q1);
    // For each point of the first segment the distance to the second is a point-segment query.
    const double brute = brute_min([&](double s) {
      const Vector3d p = p0 + s * (p1 - p0);
      const Vector3d d = q1 - q0;
      const double t =
          d.squaredNorm() > 0 ? std::clamp((p - q0).dot(d) / d.squaredNorm(), 0.0, 1.0) : 0.0;
      return (p - q0 - t * d).norm();
    });
    ASSERT_NEAR(exact, brute, 1e-7) << "case " << c;
  }
}

TEST(SegmentBoxDistance, MatchesBruteForce) {
  Rng rng(labmm::test::seed() + 1);
  const auto cases = labmm::test::case_count(2000);
  for (std::uint64_t c = 0; c < cases; ++c) {
    const Eigen::Isometry3d T = random_pose(rng);
    const Vector3d h(rng.uniform(0.01, 0.4), rng.uniform(0.01, 0.4), rng.uniform(0.01, 0.4));
    const Vector3d a = random_point(rng, 0.8);
    const Vector3d b = c % 11 == 0 ? a : Vector3d(random_point(rng, 0.8));
    const double exact = col::segment_box_distance(a, b, T, h);
    const Eigen::Isometry3d Ti = T.inverse();
    const double brute = brute_min(
        [&](double s) { return col::point_box_distance_local(Ti * (a + s * (b - a)), h); });
    ASSERT_NEAR(exact, brute, 1e-7) << "case " << c;
  }
}

TEST(CapsuleBox, AgreesWithFclCollideAwayFromContact) {
  // FCL's boolean collide() (GJK, libccd) must agree wherever the surfaces are more than 1 mm
  // apart or interpenetrate by more than 1 mm. Its distance() is only measured: issue 8 reports
  // errors up to 30 mm, which is why the model never uses it for boxes.
  Rng rng(labmm::test::seed() + 2);
  const auto cases = labmm::test::case_count(2000);
  int compared = 0;
  double worst_fcl_distance_error = 0.0;
  for (std::uint64_t c = 0; c < cases; ++c) {
    const Eigen::Isometry3d T = random_pose(rng);
    const Vector3d h(rng.uniform(0.02, 0.3), rng.uniform(0.02, 0.3), rng.uniform(0.02, 0.3));
    col::Capsule cap{random_point(rng, 0.7), random_point(rng, 0.7), rng.uniform(0.01, 0.1)};
    const double gap = col::segment_box_distance(cap.a, cap.b, T, h) - cap.radius_m;
    const bool fcl_hit = col::fcl_capsule_box_collide(cap, T, h);
    if (gap > 1e-3) {
      ++compared;
      ASSERT_FALSE(fcl_hit) << "case " << c << " gap " << gap;
      worst_fcl_distance_error = std::max(worst_fcl_distance_error,
                                          std::abs(col::fcl_capsule_box_distance(cap, T, h) - gap));
    } else if (gap == 0.0 && col::segment_box_distance(cap.a, cap.b, T, h) == 0.0) {
      ++compared;
      ASSERT_TRUE(fcl_hit) << "case " << c;
    }
  }
  EXPECT_GT(compared, static_cast<int>(cases / 2));
  std::printf("fcl capsule-box distance: worst error %.4f m over %d separated cases\n",
              worst_fcl_distance_error, compared);
}

TEST(CollisionWorld, BroadPhaseSkipsFarObjectsAndNarrowPhaseDecides) {
  col::Scene scene;
  scene.objects.push_back(col::make_box("a", {1.0, 0.0, 0.0}, {0.2, 0.2, 0.2}));
  scene.objects.push_back(col::make_box("b", {-1.0, 0.0, 0.0}, {0.2, 0.2, 0.2}));
  col::CollisionWorld world(scene);
  // Capsule whose AABB overlaps box a's but which misses the box (diagonal past the corner).
  const col::Capsule near_miss{{0.8, 0.25, 0.0}, {0.95, 0.4, 0.0}, 0.01};
  EXPECT_FALSE(world.capsule_collides(near_miss, 0.0));
  EXPECT_EQ(world.stats().narrow_box,
            0U);  // AABB 0.79..0.96 x 0.24..0.41 misses 0.9..1.1 x -0.1..0.1
  const col::Capsule corner{{0.8, 0.12, 0.0}, {0.92, 0.2, 0.0}, 0.03};
  const double d = col::segment_box_distance(corner.a, corner.b, scene.objects[0].pose,
                                             scene.objects[0].half_extents_m);
  EXPECT_EQ(world.capsule_collides(corner, 0.0), d <= 0.03);
  EXPECT_GE(world.stats().narrow_box, 1U);
  const col::Capsule through{{0.5, 0.0, 0.0}, {1.5, 0.0, 0.0}, 0.01};
  EXPECT_TRUE(world.capsule_collides(through, 0.0));
  int nearest = -1;
  EXPECT_NEAR(world.capsule_distance({{0.0, 0.0, 0.0}, {0.5, 0.0, 0.0}, 0.1}, &nearest), 0.3,
              1e-12);
  EXPECT_EQ(nearest, 0);
}

TEST(CollisionWorld, MeshesGoThroughFcl) {
  col::Scene scene;
  scene.objects.push_back(
      col::make_frustum_mesh("flask", Eigen::Isometry3d::Identity(), 0.07, 0.02, 0.22, 12));
  ASSERT_EQ(col::validate_scene(scene), "");
  col::CollisionWorld world(scene);
  EXPECT_TRUE(world.capsule_collides({{-0.2, 0.0, 0.05}, {0.2, 0.0, 0.05}, 0.01}, 0.0));
  EXPECT_FALSE(world.capsule_collides({{-0.2, 0.2, 0.05}, {0.2, 0.2, 0.05}, 0.01}, 0.0));
  // Above the narrow neck but within its AABB: the cone's slope matters.
  EXPECT_FALSE(world.capsule_collides({{0.06, -0.2, 0.21}, {0.06, 0.2, 0.21}, 0.005}, 0.0));
  EXPECT_TRUE(world.capsule_collides({{0.06, -0.2, 0.21}, {0.06, 0.2, 0.21}, 0.005}, 0.05));
  EXPECT_GE(world.stats().narrow_mesh, 3U);
  EXPECT_NEAR(world.capsule_distance({{-0.2, 0.3, 0.0}, {0.2, 0.3, 0.0}, 0.1}), 0.13, 2e-3);
}

TEST(Scene, ValidationNamesTheObject) {
  col::Scene scene;
  scene.objects.push_back(col::make_box("bad_box", {0, 0, 0}, {0.1, -0.1, 0.1}));
  EXPECT_NE(col::validate_scene(scene).find("bad_box"), std::string::npos);
  EXPECT_EQ(col::validate_scene(col::default_lab_scene()), "");
}
