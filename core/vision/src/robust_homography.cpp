#include "labmm/core/vision/robust_homography.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "labmm/core/vision/seeded_rng.hpp"

namespace labmm::core::vision {

namespace {

using Mat88 = cv::Matx<double, 8, 8>;
using Vec8 = cv::Matx<double, 8, 1>;

// The seed of every fit: the sample sequence depends only on the pairs.
constexpr std::uint64_t kSeed = 0x5EED0F417ULL;

// Centroid-0, mean-distance-√2 similarity of a point set (Hartley's normalisation).
cv::Matx33d normaliser(const std::vector<cv::Point2f>& pts) {
  double mx = 0.0;
  double my = 0.0;
  for (const auto& p : pts) {
    mx += static_cast<double>(p.x);
    my += static_cast<double>(p.y);
  }
  const double n = static_cast<double>(pts.size());
  mx /= n;
  my /= n;
  double d = 0.0;
  for (const auto& p : pts) {
    d += std::hypot(static_cast<double>(p.x) - mx, static_cast<double>(p.y) - my);
  }
  d /= n;
  const double s = d > 1e-12 ? std::sqrt(2.0) / d : 1.0;
  return {s, 0.0, -s * mx, 0.0, s, -s * my, 0.0, 0.0, 1.0};
}

cv::Point2d apply(const cv::Matx33d& t, const cv::Point2f& p) {
  return {t(0, 0) * static_cast<double>(p.x) + t(0, 2),
          t(1, 1) * static_cast<double>(p.y) + t(1, 2)};
}

double cross(const cv::Point2d& a, const cv::Point2d& b, const cv::Point2d& c) {
  return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

// The homography (h33 = 1) through four pairs; false for a degenerate sample: three points
// nearly on a line, or triangles whose orientations the map would not all keep or all flip
// (no homography does that; cv::findHomography's sample check is the same).
bool four_point(const std::array<cv::Point2d, 4>& s, const std::array<cv::Point2d, 4>& d,
                cv::Matx33d& h) {
  constexpr std::array<std::array<int, 3>, 4> kTriples = {
      {{0, 1, 2}, {0, 1, 3}, {0, 2, 3}, {1, 2, 3}}};
  int flipped = 0;
  for (const auto& t : kTriples) {
    const double cs = cross(s[t[0]], s[t[1]], s[t[2]]);
    const double cd = cross(d[t[0]], d[t[1]], d[t[2]]);
    if (std::abs(cs) < 1e-4 || std::abs(cd) < 1e-4) {
      return false;
    }
    flipped += cs * cd < 0.0 ? 1 : 0;
  }
  if (flipped != 0 && flipped != 4) {
    return false;
  }
  Mat88 a = Mat88::zeros();
  Vec8 b = Vec8::zeros();
  for (int i = 0; i < 4; ++i) {
    const double x = s[static_cast<std::size_t>(i)].x;
    const double y = s[static_cast<std::size_t>(i)].y;
    const double u = d[static_cast<std::size_t>(i)].x;
    const double v = d[static_cast<std::size_t>(i)].y;
    const int r = 2 * i;
    a(r, 0) = x;
    a(r, 1) = y;
    a(r, 2) = 1.0;
    a(r, 6) = -u * x;
    a(r, 7) = -u * y;
    b(r) = u;
    a(r + 1, 3) = x;
    a(r + 1, 4) = y;
    a(r + 1, 5) = 1.0;
    a(r + 1, 6) = -v * x;
    a(r + 1, 7) = -v * y;
    b(r + 1) = v;
  }
  Vec8 x;
  if (!cv::solve(a, b, x, cv::DECOMP_LU)) {
    return false;
  }
  h = cv::Matx33d(x(0), x(1), x(2), x(3), x(4), x(5), x(6), x(7), 1.0);
  return std::isfinite(x(0)) && std::isfinite(x(7));
}

}  // namespace

void RobustHomography::normalise(const std::vector<cv::Point2f>& src,
                                 const std::vector<cv::Point2f>& dst) {
  ts_ = normaliser(src);
  td_ = normaliser(dst);
  dst_scale_ = td_(0, 0);
  ns_.resize(src.size());
  nd_.resize(dst.size());
  for (std::size_t i = 0; i < src.size(); ++i) {
    ns_[i] = apply(ts_, src[i]);
    nd_[i] = apply(td_, dst[i]);
  }
}

cv::Matx33d RobustHomography::denormalise(const cv::Matx33d& hn) const {
  cv::Matx33d h = td_.inv() * hn * ts_;
  return h * (1.0 / h(2, 2));
}

cv::Matx33d RobustHomography::normalise_h(const cv::Matx33d& h) const {
  cv::Matx33d hn = td_ * h * ts_.inv();
  return hn * (1.0 / hn(2, 2));
}

int RobustHomography::count_inliers(const cv::Matx33d& hn, double thr2_n,
                                    std::vector<unsigned char>* mask) const {
  int count = 0;
  for (std::size_t i = 0; i < ns_.size(); ++i) {
    const double x = ns_[i].x;
    const double y = ns_[i].y;
    const double w = hn(2, 0) * x + hn(2, 1) * y + hn(2, 2);
    bool in = false;
    if (w > 1e-12) {
      const double du = (hn(0, 0) * x + hn(0, 1) * y + hn(0, 2)) / w - nd_[i].x;
      const double dv = (hn(1, 0) * x + hn(1, 1) * y + hn(1, 2)) / w - nd_[i].y;
      in = du * du + dv * dv < thr2_n;
    }
    count += in ? 1 : 0;
    if (mask != nullptr) {
      (*mask)[i] = in ? 1 : 0;
    }
  }
  return count;
}

// Levenberg–Marquardt (Gauss–Newton with a small damping that grows only when a step fails) on
// the eight parameters (h33 = 1) of the normalised homography, over the pairs `use` marks.
bool RobustHomography::gauss_newton(const std::vector<unsigned char>* use, cv::Matx33d& hn) const {
  auto cost_and_normal = [&](const cv::Matx33d& m, Mat88* jtj, Vec8* jtr) {
    double cost = 0.0;
    for (std::size_t i = 0; i < ns_.size(); ++i) {
      if (use != nullptr && (*use)[i] == 0) {
        continue;
      }
      const double x = ns_[i].x;
      const double y = ns_[i].y;
      const double w = m(2, 0) * x + m(2, 1) * y + 1.0;
      if (std::abs(w) < 1e-12) {
        continue;
      }
      const double iw = 1.0 / w;
      const double u = (m(0, 0) * x + m(0, 1) * y + m(0, 2)) * iw;
      const double v = (m(1, 0) * x + m(1, 1) * y + m(1, 2)) * iw;
      const double ru = u - nd_[i].x;
      const double rv = v - nd_[i].y;
      cost += ru * ru + rv * rv;
      if (jtj == nullptr) {
        continue;
      }
      const std::array<double, 8> ju = {x * iw, y * iw, iw,          0.0,
                                        0.0,    0.0,    -u * x * iw, -u * y * iw};
      const std::array<double, 8> jv = {0.0,    0.0, 0.0,         x * iw,
                                        y * iw, iw,  -v * x * iw, -v * y * iw};
      for (int r = 0; r < 8; ++r) {
        const auto ur = static_cast<std::size_t>(r);
        (*jtr)(r) += ju[ur] * ru + jv[ur] * rv;
        for (int c = r; c < 8; ++c) {
          const auto uc = static_cast<std::size_t>(c);
          (*jtj)(r, c) += ju[ur] * ju[uc] + jv[ur] * jv[uc];
        }
      }
    }
    return cost;
  };
  cv::Matx33d m = hn * (1.0 / hn(2, 2));
  Mat88 jtj = Mat88::zeros();
  Vec8 jtr = Vec8::zeros();
  double cost = cost_and_normal(m, &jtj, &jtr);
  double lambda = 1e-6;
  bool ok = false;
  for (int it = 0; it < 20; ++it) {
    for (int r = 0; r < 8; ++r) {
      for (int c = 0; c < r; ++c) {
        jtj(r, c) = jtj(c, r);
      }
    }
    Mat88 a = jtj;
    double max_diag = 0.0;
    for (int r = 0; r < 8; ++r) {
      max_diag = std::max(max_diag, jtj(r, r));
    }
    for (int r = 0; r < 8; ++r) {
      a(r, r) += lambda * std::max(jtj(r, r), 1e-9 * max_diag);
    }
    Vec8 step;
    if (!cv::solve(a, -jtr, step, cv::DECOMP_CHOLESKY)) {
      if (!cv::solve(a, -jtr, step, cv::DECOMP_LU)) {
        break;
      }
    }
    ok = true;  // solvable: the model is (now) a least-squares optimum or on its way there
    cv::Matx33d trial = m;
    for (int k = 0; k < 8; ++k) {
      trial.val[k] += step(k);
    }
    const double trial_cost = cost_and_normal(trial, nullptr, nullptr);
    if (trial_cost <= cost) {
      const bool converged = cost - trial_cost <= 1e-14 * std::max(cost, 1e-30) ||
                             cv::norm(step, cv::NORM_INF) < 1e-12;
      m = trial;
      lambda = std::max(lambda * 0.1, 1e-9);
      jtj = Mat88::zeros();
      jtr = Vec8::zeros();
      cost = cost_and_normal(m, &jtj, &jtr);
      if (converged) {
        break;
      }
    } else {
      lambda *= 10.0;
      if (lambda > 1e6) {
        break;
      }
    }
  }
  hn = m;
  return ok;
}

bool RobustHomography::fit(const std::vector<cv::Point2f>& src, const std::vector<cv::Point2f>& dst,
                           double threshold_px, int max_iterations, double confidence,
                           std::vector<unsigned char>& inliers, cv::Matx33d& h) {
  const std::size_t n = std::min(src.size(), dst.size());
  if (n < 4) {
    return false;
  }
  normalise(src, dst);
  const double thr2_n = threshold_px * threshold_px * dst_scale_ * dst_scale_;
  SeededRng rng(kSeed ^ static_cast<std::uint64_t>(n));
  cv::Matx33d best = cv::Matx33d::eye();
  int best_count = 0;
  int needed = std::max(1, max_iterations);
  const double log_fail = std::log(std::max(1e-12, 1.0 - confidence));
  for (int it = 0; it < needed; ++it) {
    std::array<std::size_t, 4> idx{};
    for (std::size_t k = 0; k < 4; ++k) {
      bool fresh = false;
      while (!fresh) {
        idx[k] = static_cast<std::size_t>(rng.index(n));
        fresh = std::find(idx.begin(), idx.begin() + static_cast<std::ptrdiff_t>(k), idx[k]) ==
                idx.begin() + static_cast<std::ptrdiff_t>(k);
      }
    }
    std::array<cv::Point2d, 4> s{};
    std::array<cv::Point2d, 4> d{};
    for (std::size_t k = 0; k < 4; ++k) {
      s[k] = ns_[idx[k]];
      d[k] = nd_[idx[k]];
    }
    cv::Matx33d hn;
    if (!four_point(s, d, hn)) {
      continue;
    }
    const int count = count_inliers(hn, thr2_n, nullptr);
    if (count > best_count) {
      best_count = count;
      best = hn;
      // Samples still needed for `confidence` that one was all inliers.
      const double w = static_cast<double>(count) / static_cast<double>(n);
      const double p_good = w * w * w * w;
      if (p_good >= 1.0 - 1e-12) {
        needed = std::min(needed, it + 1);
      } else {
        const double k = log_fail / std::log(1.0 - p_good);
        if (k < static_cast<double>(needed)) {
          needed = std::max(it + 1, static_cast<int>(std::ceil(k)));
        }
      }
    }
  }
  if (best_count < 4) {
    return false;
  }
  // The inliers are those of the best sample, as cv::findHomography's are: re-scoring them
  // against the least-squares model (a "local optimisation") admitted points LK had pulled part
  // way under an occluder and moved the corners by up to 0.1 px more (refiner_options_test).
  mask_.resize(n);
  count_inliers(best, thr2_n, &mask_);
  cv::Matx33d hn = best;
  gauss_newton(&mask_, hn);
  inliers.assign(mask_.begin(), mask_.end());
  h = denormalise(hn);
  return std::isfinite(h(0, 0)) && std::isfinite(h(2, 1));
}

bool RobustHomography::refine(const std::vector<cv::Point2f>& src,
                              const std::vector<cv::Point2f>& dst, cv::Matx33d& h) {
  if (src.size() < 4 || src.size() != dst.size()) {
    return false;
  }
  normalise(src, dst);
  cv::Matx33d hn = normalise_h(h);
  if (!gauss_newton(nullptr, hn)) {
    return false;
  }
  const cv::Matx33d out = denormalise(hn);
  if (!std::isfinite(out(0, 0)) || !std::isfinite(out(2, 1))) {
    return false;
  }
  h = out;
  return true;
}

}  // namespace labmm::core::vision
