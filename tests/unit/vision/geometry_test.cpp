// Pose maths, quadrilateral gates and the seeded generator: the pure logic of core/vision.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include <opencv2/calib3d.hpp>

#include "labmm/core/vision/object_pose.hpp"
#include "labmm/core/vision/planar_template.hpp"
#include "labmm/core/vision/quad_gate.hpp"
#include "labmm/core/vision/seeded_rng.hpp"
#include "labmm/test/test_options.hpp"

namespace v = labmm::core::vision;

namespace {

cv::Matx33d rz(double a) {
  return {std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1};
}
cv::Matx33d ry(double a) {
  return {std::cos(a), 0, std::sin(a), 0, 1, 0, -std::sin(a), 0, std::cos(a)};
}
cv::Matx33d rx(double a) {
  return {1, 0, 0, 0, std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a)};
}
constexpr double kDeg = 3.141592653589793 / 180.0;

}  // namespace

TEST(ObjectPose, RpyRoundTripsOverRandomAngles) {
  v::SeededRng rng(labmm::test::seed());
  const auto n = labmm::test::case_count(200);
  for (std::uint64_t i = 0; i < n; ++i) {
    const double roll = rng.uniform(-179.0, 179.0);
    const double pitch = rng.uniform(-89.0, 89.0);
    const double yaw = rng.uniform(-179.0, 179.0);
    v::ObjectPose p;
    p.r = rz(yaw * kDeg) * ry(pitch * kDeg) * rx(roll * kDeg);
    const auto rpy = p.rpy_deg();
    EXPECT_NEAR(rpy[0], roll, 1e-7);
    EXPECT_NEAR(rpy[1], pitch, 1e-7);
    EXPECT_NEAR(rpy[2], yaw, 1e-7);
  }
}

TEST(ObjectPose, QuaternionMatchesRodrigues) {
  v::SeededRng rng(labmm::test::seed() + 1);
  for (int i = 0; i < 200; ++i) {
    cv::Vec3d axis(rng.normal(), rng.normal(), rng.normal());
    axis /= cv::norm(axis);
    const double angle = rng.uniform(0.0, 3.1);
    cv::Matx33d r;
    cv::Rodrigues(cv::Vec3d(axis * angle), r);
    v::ObjectPose p;
    p.r = r;
    const auto q = p.quaternion_xyzw();
    EXPECT_NEAR(q[3], std::cos(angle / 2), 1e-9);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(q[static_cast<std::size_t>(k)], axis[k] * std::sin(angle / 2), 1e-9);
    }
  }
}

TEST(ObjectPose, SourceEulerFollowsThePaper) {
  // θ = atan(j_z), φ = asin(−i_z), ψ = atan2(i_y, i_x) with R = [i j k].
  v::ObjectPose p;
  p.r = rz(30 * kDeg) * ry(20 * kDeg) * rx(10 * kDeg);
  const auto e = p.source_euler_deg();
  EXPECT_NEAR(e[0], std::asin(-p.r(2, 0)) / kDeg, 1e-9);
  EXPECT_NEAR(e[1], std::atan(p.r(2, 1)) / kDeg, 1e-9);
  EXPECT_NEAR(e[2], 30.0, 1e-9);
  EXPECT_NEAR(e[0], 20.0, 1e-9);
}

TEST(ObjectPose, NearestRotationAndError) {
  const cv::Matx33d r = rz(0.3) * rx(0.2);
  cv::Matx33d noisy = r;
  noisy(0, 1) += 0.01;
  const cv::Matx33d n = v::nearest_rotation(noisy);
  EXPECT_NEAR(cv::determinant(n), 1.0, 1e-12);
  EXPECT_LT(v::rotation_error_deg(n, r), 0.5);
  EXPECT_NEAR(v::rotation_error_deg(r, r * rz(5 * kDeg)), 5.0, 1e-9);
}

TEST(PlanarTemplate, ObjectFrameIsTheSources) {
  const cv::Mat img(101, 201, CV_8UC1, cv::Scalar(0));
  const v::PlanarTemplate t("t", img, 0.2, 0.1);
  const cv::Point2d c = t.to_metres({100, 50});
  EXPECT_NEAR(c.x, 0.0, 1e-12);
  EXPECT_NEAR(c.y, 0.0, 1e-12);
  // x toward the right edge, y toward the top edge (image rows grow downward).
  EXPECT_GT(t.to_metres({200, 50}).x, 0.09);
  EXPECT_GT(t.to_metres({100, 0}).y, 0.045);
  const cv::Matx33d a = t.pixels_to_metres();
  const cv::Vec3d m = a * cv::Vec3d(200, 0, 1);
  EXPECT_NEAR(m[0], t.to_metres({200, 0}).x, 1e-12);
  EXPECT_NEAR(m[1], t.to_metres({200, 0}).y, 1e-12);
  EXPECT_THROW(v::PlanarTemplate("bad", img, 0.0, 0.1), std::invalid_argument);
}

TEST(QuadGate, AcceptsAPerspectiveViewOfTheTemplate) {
  const std::array<cv::Point2d, 4> c = {cv::Point2d{100, 100}, {300, 110}, {290, 260}, {110, 250}};
  EXPECT_EQ(v::check_quadrilateral(c, {640, 480}, 200.0 / 150.0, {}), v::GateResult::kPassed);
}

TEST(QuadGate, RejectsMirroredSelfCrossingTinyAndStretched) {
  const v::GateConfig g;
  const cv::Size img(640, 480);
  // Mirror image: the same corners traversed the other way round.
  const std::array<cv::Point2d, 4> mirrored = {
      cv::Point2d{300, 100}, {100, 100}, {100, 250}, {300, 250}};
  EXPECT_EQ(v::check_quadrilateral(mirrored, img, 200.0 / 150.0, g), v::GateResult::kMirrored);
  const std::array<cv::Point2d, 4> bowtie = {
      cv::Point2d{100, 100}, {300, 250}, {300, 100}, {100, 250}};
  EXPECT_EQ(v::check_quadrilateral(bowtie, img, 200.0 / 150.0, g), v::GateResult::kNotConvex);
  const std::array<cv::Point2d, 4> concave = {
      cv::Point2d{100, 100}, {300, 100}, {150, 150}, {100, 250}};
  EXPECT_EQ(v::check_quadrilateral(concave, img, 200.0 / 150.0, g), v::GateResult::kNotConvex);
  const std::array<cv::Point2d, 4> tiny = {
      cv::Point2d{100, 100}, {105, 100}, {105, 104}, {100, 104}};
  EXPECT_EQ(v::check_quadrilateral(tiny, img, 5.0 / 4.0, g), v::GateResult::kImplausibleSize);
  const std::array<cv::Point2d, 4> sliver = {
      cv::Point2d{100, 100}, {600, 100}, {600, 130}, {100, 130}};
  EXPECT_EQ(v::check_quadrilateral(sliver, img, 1.0, g), v::GateResult::kImplausibleAspect);
  const std::array<cv::Point2d, 4> needle = {
      cv::Point2d{100, 100}, {400, 100}, {420, 110}, {120, 110.5}};
  EXPECT_NE(v::check_quadrilateral(needle, img, 1.0, g), v::GateResult::kPassed);
  const std::array<cv::Point2d, 4> nan = {
      cv::Point2d{NAN, 100}, {300, 100}, {300, 250}, {100, 250}};
  EXPECT_EQ(v::check_quadrilateral(nan, img, 1.0, g), v::GateResult::kDegenerateHomography);
}

TEST(QuadGate, ProjectCornersRejectsAHorizonThroughTheTemplate) {
  std::array<cv::Point2d, 4> c{};
  EXPECT_TRUE(v::project_corners(cv::Matx33d::eye(), 100, 50, c));
  EXPECT_DOUBLE_EQ(c[2].x, 99.0);
  EXPECT_DOUBLE_EQ(c[2].y, 49.0);
  // w = 1 − x/50 changes sign between x = 0 and x = 99.
  const cv::Matx33d h(1, 0, 0, 0, 1, 0, -0.02, 0, 1);
  EXPECT_FALSE(v::project_corners(h, 100, 50, c));
}

TEST(SeededRng, SameSeedSameStreamAndRangesHold) {
  v::SeededRng a(42);
  v::SeededRng b(42);
  v::SeededRng c(43);
  bool differs = false;
  double sum = 0.0;
  double sq = 0.0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const std::uint64_t x = a.next_u64();
    EXPECT_EQ(x, b.next_u64());
    differs = differs || x != c.next_u64();
    const double u = a.uniform01();
    b.uniform01();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    const double g = a.normal();
    b.normal();
    sum += g;
    sq += g * g;
  }
  EXPECT_TRUE(differs);
  EXPECT_NEAR(sum / n, 0.0, 0.03);
  EXPECT_NEAR(sq / n, 1.0, 0.05);
  // A known value pins the stream across platforms (SplitMix64 of seed 0).
  v::SeededRng z(0);
  EXPECT_EQ(z.next_u64(), 0xE220A8397B1DCDAFULL);
}
