// RobustHomography, the refiner's RANSAC + least-squares fit, on seeded synthetic pairs: random
// plane-induced homographies, LK-like noise (0.1–0.3 px) and gross outliers (0–45 %). It must
// reject every gross outlier, keep at least ¾ of the true inliers, land within a fraction of a
// pixel of the truth, return the least-squares optimum on its inliers, and reach a reprojection
// cost no worse than cv::findHomography's (RANSAC + LM, what it replaced) on the same pairs.
// `--cases N` sets the number of random problems.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include <opencv2/calib3d.hpp>

#include "labmm/core/vision/robust_homography.hpp"
#include "labmm/core/vision/seeded_rng.hpp"
#include "labmm/test/test_options.hpp"

namespace v = labmm::core::vision;

namespace {

cv::Point2f apply(const cv::Matx33d& h, const cv::Point2f& p) {
  const cv::Vec3d q = h * cv::Vec3d(p.x, p.y, 1.0);
  return {static_cast<float>(q[0] / q[2]), static_cast<float>(q[1] / q[2])};
}

// A template of 600 × 450 px seen by a 615-px camera at 0.3–1.0 m, tilted up to 45°.
cv::Matx33d random_homography(v::SeededRng& rng) {
  const double f = 615.0;
  const cv::Matx33d k(f, 0, 320, 0, f, 240, 0, 0, 1);
  const double tilt = rng.uniform(0.0, 0.785);
  const double az = rng.uniform(0.0, 6.283);
  const double spin = rng.uniform(0.0, 6.283);
  cv::Matx33d r;
  cv::Rodrigues(cv::Vec3d(std::cos(az) * tilt, std::sin(az) * tilt, 0.0), r);
  cv::Matx33d rz;
  cv::Rodrigues(cv::Vec3d(0.0, 0.0, spin), rz);
  r = r * rz;
  const double z = rng.uniform(0.3, 1.0);
  const cv::Vec3d t(rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05), z);
  // Template pixel → metres on the plane (0.22 m wide), centred.
  const double s = 0.22 / 600.0;
  const cv::Matx33d a(s, 0, -300 * s, 0, -s, 225 * s, 0, 0, 1);
  const cv::Matx33d rt(r(0, 0), r(0, 1), t[0], r(1, 0), r(1, 1), t[1], r(2, 0), r(2, 1), t[2]);
  cv::Matx33d h = k * rt * a;
  return h * (1.0 / h(2, 2));
}

double cost(const cv::Matx33d& h, const std::vector<cv::Point2f>& s,
            const std::vector<cv::Point2f>& d, const std::vector<unsigned char>& use) {
  double c = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (use[i] != 0) {
      const cv::Point2f e = apply(h, s[i]) - d[i];
      c += static_cast<double>(e.dot(e));
    }
  }
  return c;
}

double worst_corner(const cv::Matx33d& a, const cv::Matx33d& b) {
  double worst = 0.0;
  for (const cv::Point2f c :
       {cv::Point2f(0, 0), cv::Point2f(599, 0), cv::Point2f(599, 449), cv::Point2f(0, 449)}) {
    worst = std::max(worst, static_cast<double>(cv::norm(apply(a, c) - apply(b, c))));
  }
  return worst;
}

}  // namespace

TEST(RobustHomography, FindsTheInliersAndMatchesFindHomographysCost) {
  v::SeededRng rng(labmm::test::seed());
  v::RobustHomography fit;
  const auto n_cases = labmm::test::case_count(200);
  for (std::uint64_t c = 0; c < n_cases; ++c) {
    const cv::Matx33d truth = random_homography(rng);
    const int n = 40 + static_cast<int>(rng.index(130));
    const double outlier_share = rng.uniform(0.0, 0.45);
    const double sigma = rng.uniform(0.1, 0.3);
    std::vector<cv::Point2f> src;
    std::vector<cv::Point2f> dst;
    std::vector<unsigned char> is_inlier;
    for (int i = 0; i < n; ++i) {
      const cv::Point2f p(static_cast<float>(rng.uniform(0, 599)),
                          static_cast<float>(rng.uniform(0, 449)));
      cv::Point2f q = apply(truth, p);
      const bool outlier = rng.chance(outlier_share);
      if (outlier) {
        // Gross: 5–40 px off (an LK window that followed an occluder's edge).
        const double ang = rng.uniform(0.0, 6.283);
        const double len = rng.uniform(5.0, 40.0);
        q += cv::Point2f(static_cast<float>(len * std::cos(ang)),
                         static_cast<float>(len * std::sin(ang)));
      } else {
        q += cv::Point2f(static_cast<float>(sigma * rng.normal()),
                         static_cast<float>(sigma * rng.normal()));
      }
      src.push_back(p);
      dst.push_back(q);
      is_inlier.push_back(outlier ? 0 : 1);
    }
    std::vector<unsigned char> mask;
    cv::Matx33d h;
    ASSERT_TRUE(fit.fit(src, dst, 1.5, 500, 0.999, mask, h)) << "case " << c;
    ASSERT_EQ(mask.size(), src.size());
    int missed = 0;
    int admitted = 0;
    for (std::size_t i = 0; i < src.size(); ++i) {
      missed += is_inlier[i] != 0 && mask[i] == 0 ? 1 : 0;
      admitted += is_inlier[i] == 0 && mask[i] != 0 ? 1 : 0;
    }
    // An outlier of ≥ 5 px never fits. The inliers are those of the best 4-point sample (as
    // cv::findHomography's), whose extrapolation error leaves some noisy true inliers out.
    EXPECT_EQ(admitted, 0) << "case " << c;
    int true_inliers = 0;
    for (const auto t : is_inlier) {
      true_inliers += t;
    }
    EXPECT_LE(missed, true_inliers / 4) << "case " << c;
    // The returned model is the least-squares optimum on its inliers: refining it again moves
    // nothing.
    std::vector<cv::Point2f> s_own;
    std::vector<cv::Point2f> d_own;
    for (std::size_t i = 0; i < src.size(); ++i) {
      if (mask[i] != 0) {
        s_own.push_back(src[i]);
        d_own.push_back(dst[i]);
      }
    }
    cv::Matx33d h_again = h;
    ASSERT_TRUE(fit.refine(s_own, d_own, h_again));
    EXPECT_LE(cost(h, src, dst, mask), cost(h_again, src, dst, mask) * (1.0 + 1e-6) + 1e-9)
        << "case " << c;
    // 40–170 pairs with σ ≤ 0.3 px put the extrapolated corners a few tenths of a pixel off.
    EXPECT_LT(worst_corner(h, truth), 0.75) << "case " << c;

    // cv::findHomography (RANSAC + LM) on the same pairs: our least-squares cost on its inliers
    // is no worse than its own (both minimise the same reprojection error).
    std::vector<unsigned char> cv_mask;
    const cv::Mat hm = cv::findHomography(src, dst, cv::RANSAC, 1.5, cv_mask, 500, 0.999);
    ASSERT_FALSE(hm.empty());
    const cv::Matx33d hc(hm);
    cv::Matx33d h_on_theirs = h;
    std::vector<cv::Point2f> s_in;
    std::vector<cv::Point2f> d_in;
    for (std::size_t i = 0; i < src.size(); ++i) {
      if (cv_mask[i] != 0) {
        s_in.push_back(src[i]);
        d_in.push_back(dst[i]);
      }
    }
    ASSERT_TRUE(fit.refine(s_in, d_in, h_on_theirs));
    EXPECT_LE(cost(h_on_theirs, src, dst, cv_mask), cost(hc, src, dst, cv_mask) * 1.0001 + 1e-9)
        << "case " << c;
  }
}

TEST(RobustHomography, SamePairsSameResult) {
  v::SeededRng rng(7);
  const cv::Matx33d truth = random_homography(rng);
  std::vector<cv::Point2f> src;
  std::vector<cv::Point2f> dst;
  for (int i = 0; i < 100; ++i) {
    const cv::Point2f p(static_cast<float>(rng.uniform(0, 599)),
                        static_cast<float>(rng.uniform(0, 449)));
    src.push_back(p);
    dst.push_back(apply(truth, p) + cv::Point2f(i % 5 == 0 ? 20.0F : 0.0F, 0.0F));
  }
  v::RobustHomography a;
  v::RobustHomography b;
  std::vector<unsigned char> ma;
  std::vector<unsigned char> mb;
  cv::Matx33d ha;
  cv::Matx33d hb;
  ASSERT_TRUE(a.fit(src, dst, 1.5, 500, 0.999, ma, ha));
  ASSERT_TRUE(a.fit(src, dst, 1.5, 500, 0.999, ma, ha));  // a used object: no state carried
  ASSERT_TRUE(b.fit(src, dst, 1.5, 500, 0.999, mb, hb));
  EXPECT_EQ(ma, mb);
  for (int k = 0; k < 9; ++k) {
    EXPECT_EQ(ha.val[k], hb.val[k]);
  }
  int in = 0;
  for (const auto m : ma) {
    in += m;
  }
  EXPECT_GE(in, 75);  // 20 pairs are 20 px off; the other 80 are exact
  EXPECT_LE(in, 80);
}

TEST(RobustHomography, RefusesTooFewOrDegeneratePairs) {
  v::RobustHomography fit;
  std::vector<unsigned char> mask;
  cv::Matx33d h = cv::Matx33d::eye();
  const std::vector<cv::Point2f> three = {{0, 0}, {10, 0}, {0, 10}};
  EXPECT_FALSE(fit.fit(three, three, 1.5, 500, 0.999, mask, h));
  // All on one line: no sample defines a homography.
  std::vector<cv::Point2f> line;
  for (int i = 0; i < 20; ++i) {
    line.emplace_back(static_cast<float>(i * 10), static_cast<float>(i * 5));
  }
  EXPECT_FALSE(fit.fit(line, line, 1.5, 500, 0.999, mask, h));
  EXPECT_FALSE(fit.refine(three, three, h));
}
