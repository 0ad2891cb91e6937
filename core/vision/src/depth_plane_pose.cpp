#include <algorithm>
#include <cmath>
#include <vector>

#include "labmm/core/vision/pose_estimators.hpp"

namespace labmm::core::vision {

namespace {

constexpr int kMaxSamples = 2500;
constexpr int kRansacIterations = 48;
constexpr double kShrink = 0.06;  // stay off the cover's edges (invalid bands, mixed pixels)

struct Plane {
  cv::Vec3d n;  // unit normal, toward the camera
  double d;     // n·X = d (d < 0 for a plane in front of the camera with n toward it)
};

bool plane_from_points(const cv::Vec3d& a, const cv::Vec3d& b, const cv::Vec3d& c, Plane& p) {
  cv::Vec3d n = (b - a).cross(c - a);
  const double len = cv::norm(n);
  if (len < 1e-12) {
    return false;
  }
  n /= len;
  p.n = n;
  p.d = n.dot(a);
  return true;
}

// Orthogonal least squares: the normal is the covariance's smallest eigenvector.
bool fit_plane(const std::vector<cv::Vec3d>& pts, const std::vector<unsigned char>& use, Plane& p) {
  cv::Vec3d mean(0, 0, 0);
  int n = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (use[i] != 0) {
      mean += pts[i];
      ++n;
    }
  }
  if (n < 3) {
    return false;
  }
  mean /= static_cast<double>(n);
  cv::Matx33d cov = cv::Matx33d::zeros();
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (use[i] != 0) {
      const cv::Vec3d d = pts[i] - mean;
      cov += d * d.t();
    }
  }
  cv::Matx31d evals;
  cv::Matx33d evecs;
  cv::eigen(cov, evals, evecs);  // descending; the last row is the normal
  p.n = cv::Vec3d(evecs(2, 0), evecs(2, 1), evecs(2, 2));
  p.d = p.n.dot(mean);
  return true;
}

}  // namespace

DepthPlaneResult estimate_pose_depth_plane(const PoseInput& in, SeededRng& rng, int min_samples,
                                           ObjectPose& out) {
  DepthPlaneResult res;
  if (in.depth.empty() || in.tpl == nullptr || in.template_points == nullptr ||
      in.image_points == nullptr || in.image_points->size() < 4) {
    return res;
  }
  const double tw = in.tpl->width_px();
  const double th = in.tpl->height_px();
  std::array<cv::Point2d, 4> quad;
  const std::array<cv::Vec3d, 4> tc = {cv::Vec3d{0, 0, 1}, cv::Vec3d{tw - 1, 0, 1},
                                       cv::Vec3d{tw - 1, th - 1, 1}, cv::Vec3d{0, th - 1, 1}};
  double x0 = 1e18;
  double y0 = 1e18;
  double x1 = -1e18;
  double y1 = -1e18;
  for (std::size_t i = 0; i < 4; ++i) {
    const cv::Vec3d q = in.h * tc[i];
    quad[i] = {q[0] / q[2], q[1] / q[2]};
    x0 = std::min(x0, quad[i].x);
    y0 = std::min(y0, quad[i].y);
    x1 = std::max(x1, quad[i].x);
    y1 = std::max(y1, quad[i].y);
  }
  x0 = std::max(0.0, std::floor(x0));
  y0 = std::max(0.0, std::floor(y0));
  x1 = std::min(in.depth.cols - 1.0, std::ceil(x1));
  y1 = std::min(in.depth.rows - 1.0, std::ceil(y1));
  if (x1 <= x0 || y1 <= y0) {
    return res;
  }
  const double area = (x1 - x0 + 1) * (y1 - y0 + 1);
  const int step = std::max(1, static_cast<int>(std::ceil(std::sqrt(area / kMaxSamples))));
  const cv::Matx33d hinv = in.h.inv();
  std::vector<cv::Vec3d> pts;
  pts.reserve(kMaxSamples * 2);
  for (int v = static_cast<int>(y0); v <= static_cast<int>(y1); v += step) {
    const auto* row = in.depth.ptr<std::uint16_t>(v);
    for (int u = static_cast<int>(x0); u <= static_cast<int>(x1); u += step) {
      if (row[u] == 0) {
        continue;
      }
      const cv::Vec3d t = hinv * cv::Vec3d(u, v, 1.0);
      const double a = t[0] / t[2];
      const double b = t[1] / t[2];
      if (a < kShrink * tw || a > (1.0 - kShrink) * tw || b < kShrink * th ||
          b > (1.0 - kShrink) * th) {
        continue;
      }
      pts.push_back(in.camera.ray(u, v) * (row[u] * in.depth_unit_m));
    }
  }
  res.samples = static_cast<int>(pts.size());
  if (res.samples < std::max(min_samples, 3)) {
    return res;
  }
  std::vector<double> z(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    z[i] = pts[i][2];
  }
  std::nth_element(z.begin(), z.begin() + static_cast<std::ptrdiff_t>(z.size() / 2), z.end());
  const double z_med = z[z.size() / 2];
  // First threshold: a stereo camera's noise grows with Z²; this is loose (≈ 4σ of a D435) and
  // only separates the cover from an occluder or the background.
  const double tau0 = std::max(0.004, 0.015 * z_med * z_med);
  Plane best{};
  int best_count = -1;
  for (int it = 0; it < kRansacIterations; ++it) {
    const auto& a = pts[rng.index(pts.size())];
    const auto& b = pts[rng.index(pts.size())];
    const auto& c = pts[rng.index(pts.size())];
    Plane p{};
    if (!plane_from_points(a, b, c, p)) {
      continue;
    }
    int count = 0;
    for (const auto& q : pts) {
      count += std::abs(p.n.dot(q) - p.d) < tau0 ? 1 : 0;
    }
    if (count > best_count) {
      best_count = count;
      best = p;
    }
  }
  if (best_count < 3) {
    return res;
  }
  std::vector<unsigned char> use(pts.size());
  double tau = tau0;
  std::vector<double> resid;
  Plane plane = best;
  for (int round = 0; round < 3; ++round) {
    for (std::size_t i = 0; i < pts.size(); ++i) {
      use[i] = std::abs(plane.n.dot(pts[i]) - plane.d) < tau ? 1 : 0;
    }
    if (!fit_plane(pts, use, plane)) {
      return res;
    }
    resid.clear();
    for (std::size_t i = 0; i < pts.size(); ++i) {
      if (use[i] != 0) {
        resid.push_back(std::abs(plane.n.dot(pts[i]) - plane.d));
      }
    }
    std::nth_element(resid.begin(), resid.begin() + static_cast<std::ptrdiff_t>(resid.size() / 2),
                     resid.end());
    const double mad = resid[resid.size() / 2];
    tau = std::max(3.0 * 1.4826 * mad, 0.0005);
  }
  int inliers = 0;
  double sq = 0.0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const double r = std::abs(plane.n.dot(pts[i]) - plane.d);
    if (r < tau) {
      ++inliers;
      sq += r * r;
    }
  }
  res.plane_inliers = inliers;
  res.rms_m = std::sqrt(sq / std::max(1, inliers));
  if (inliers < std::max(min_samples, 3) / 2) {
    return res;
  }
  // Rays of the inlier image points meet the plane; align the metric template points to them.
  const auto& tp = *in.template_points;
  const auto& ip = *in.image_points;
  const std::size_t n = tp.size();
  std::vector<cv::Vec3d> p3(n);
  std::vector<cv::Vec3d> q3(n);
  cv::Vec3d mp(0, 0, 0);
  cv::Vec3d mq(0, 0, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const cv::Vec3d ray = in.camera.ray(ip[i].x, ip[i].y);
    const double denom = plane.n.dot(ray);
    if (std::abs(denom) < 1e-9) {
      return res;
    }
    p3[i] = ray * (plane.d / denom);
    const cv::Point2d m = in.tpl->to_metres(cv::Point2d(tp[i].x, tp[i].y));
    q3[i] = cv::Vec3d(m.x, m.y, 0.0);
    mp += p3[i];
    mq += q3[i];
  }
  mp /= static_cast<double>(n);
  mq /= static_cast<double>(n);
  cv::Matx33d cov = cv::Matx33d::zeros();
  double var_q = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const cv::Vec3d dp = p3[i] - mp;
    const cv::Vec3d dq = q3[i] - mq;
    cov += dp * dq.t();
    var_q += dq.dot(dq);
  }
  cov *= 1.0 / static_cast<double>(n);
  var_q /= static_cast<double>(n);
  if (var_q < 1e-12) {
    return res;
  }
  // Umeyama (1991). The template points are planar, so the third singular value is zero and
  // the sign correction alone fixes the third axis (det R = +1).
  cv::Matx33d u;
  cv::Matx33d vt;
  cv::Matx31d w;
  cv::SVD::compute(cov, w, u, vt);
  cv::Matx33d s = cv::Matx33d::eye();
  if (cv::determinant(u) * cv::determinant(vt) < 0.0) {
    s(2, 2) = -1.0;
  }
  const cv::Matx33d r = u * s * vt;
  const double scale = (w(0) * s(0, 0) + w(1) * s(1, 1) + w(2) * s(2, 2)) / var_q;
  if (!(scale > 0.5 && scale < 2.0)) {
    return res;  // the depth and the metric template disagree: wrong size or a wrong surface
  }
  const cv::Vec3d t = mp - scale * (r * mq);
  out.r = r;
  out.t_m = t / scale;
  res.depth_scale = scale;
  res.ok = true;
  return res;
}

}  // namespace labmm::core::vision
