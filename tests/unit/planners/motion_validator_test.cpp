// Motion validation at a resolution against a dense reference, with an analytic validator.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "labmm/planners/motion/motion_validator.hpp"
#include "labmm/planners/motion/rng.hpp"
#include "labmm/test/test_options.hpp"

namespace mo = labmm::planners::motion;
using mo::JointVector;

namespace {

// Free space minus a few balls in joint space; records every state asked about.
class BallsValidator final : public mo::StateValidator {
 public:
  std::vector<JointVector> centres;
  std::vector<double> radii;
  std::vector<JointVector> asked;
  bool is_valid(const JointVector& q) override {
    asked.push_back(q);
    for (std::size_t i = 0; i < centres.size(); ++i) {
      if ((q - centres[i]).norm() < radii[i]) {
        return false;
      }
    }
    return true;
  }
};

}  // namespace

TEST(MotionValidator, ChecksExactlyTheResolutionGridInBisectionOrder) {
  BallsValidator v;
  mo::MotionValidator mv(v, 0.05);
  const JointVector a = JointVector::Zero();
  JointVector b = JointVector::Zero();
  b[0] = 1.0;  // 20 segments: 19 interior states and the end
  ASSERT_TRUE(mv.check_motion(a, b));
  ASSERT_EQ(v.asked.size(), 20U);
  EXPECT_NEAR(v.asked[0][0], 1.0, 1e-15);  // the end first
  EXPECT_NEAR(v.asked[1][0], 16.0 / 20.0,
              1e-12);  // then the coarsest dyadic point (stride 32: i = 16)
  std::vector<int> seen(21, 0);
  for (const JointVector& q : v.asked) {
    seen[static_cast<std::size_t>(std::lround(q[0] * 20.0))] += 1;
  }
  for (int i = 1; i <= 20; ++i) {
    EXPECT_EQ(seen[static_cast<std::size_t>(i)], 1) << i;
  }
  EXPECT_EQ(seen[0], 0);  // the start is assumed valid
}

TEST(MotionValidator, AgreesWithADenseSweepOnTheSameGrid) {
  mo::Rng rng(labmm::test::seed());
  const auto cases = labmm::test::case_count(300);
  for (std::uint64_t c = 0; c < cases; ++c) {
    BallsValidator v;
    for (int k = 0; k < 3; ++k) {
      JointVector centre;
      for (int j = 0; j < 6; ++j) {
        centre[j] = rng.uniform(-1.0, 1.0);
      }
      v.centres.push_back(centre);
      v.radii.push_back(rng.uniform(0.05, 0.5));
    }
    JointVector a;
    JointVector b;
    for (int j = 0; j < 6; ++j) {
      a[j] = rng.uniform(-1.5, 1.5);
      b[j] = rng.uniform(-1.5, 1.5);
    }
    const double res = 0.05;
    mo::MotionValidator mv(v, res);
    const bool fast = mv.check_motion(a, b);
    const int n = static_cast<int>(std::ceil((b - a).norm() / res));
    bool dense = true;
    for (int i = 1; i <= n; ++i) {
      dense = dense && v.is_valid(a + (b - a) * (static_cast<double>(i) / n));
    }
    ASSERT_EQ(fast, dense) << "case " << c;
    EXPECT_LE(mv.state_checks(), static_cast<std::uint64_t>(n));
  }
}

// A step count that does not fit (a resolution far below the range, a non-finite joint value)
// refuses the motion: it must never pass as "valid" without a check.
TEST(MotionValidator, RefusesAMotionWhoseStepCountDoesNotFit) {
  BallsValidator v;
  mo::MotionValidator mv(v, mo::kMinResolutionRad);
  const JointVector a = JointVector::Zero();
  JointVector b = JointVector::Zero();
  b[0] = 1e7;  // 1e10 steps: beyond kMaxMotionSteps (and beyond an int)
  EXPECT_FALSE(mv.check_motion(a, b));
  b[0] = std::nan("");
  EXPECT_FALSE(mv.check_motion(a, b));
  b[0] = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(mv.check_motion(a, b));
  EXPECT_EQ(v.asked.size(), 0U);  // refused, not checked at a wrapped count
  // The longest motion within UR joint limits (every joint -2π to 2π) at the finest resolution
  // is checked in full.
  const JointVector lo = JointVector::Constant(-2.0 * M_PI);
  const JointVector hi = JointVector::Constant(2.0 * M_PI);
  EXPECT_TRUE(mv.check_motion(lo, hi));
  EXPECT_EQ(v.asked.size(), static_cast<std::size_t>(std::ceil((hi - lo).norm() / 1e-3)));
}

TEST(MotionValidator, RefusesAResolutionOutsideItsRange) {
  BallsValidator v;
  for (const double r :
       {0.0, -0.05, 1e-10, 9.99e-4, 0.51, std::nan(""), std::numeric_limits<double>::infinity()}) {
    EXPECT_THROW(mo::MotionValidator(v, r), std::invalid_argument) << r;
  }
  EXPECT_NO_THROW(mo::MotionValidator(v, mo::kMinResolutionRad));
  EXPECT_NO_THROW(mo::MotionValidator(v, mo::kMaxResolutionRad));
  EXPECT_FALSE(mo::motion_steps(1.0, 1e-10).has_value());
  EXPECT_EQ(mo::motion_steps(1.0, 0.05).value(), 20);
  EXPECT_EQ(mo::motion_steps(0.0, 0.05).value(), 0);
}
