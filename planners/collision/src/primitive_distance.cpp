#include "labmm/planners/collision/primitive_distance.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace labmm::planners::collision {

double segment_segment_distance(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                                const Eigen::Vector3d& q0, const Eigen::Vector3d& q1) {
  // Minimise |p0 + s·d1 - q0 - t·d2|² over the unit square: the unconstrained optimum clamped,
  // then each parameter re-solved against the other's clamped value.
  const Eigen::Vector3d d1 = p1 - p0;
  const Eigen::Vector3d d2 = q1 - q0;
  const Eigen::Vector3d r = p0 - q0;
  const double a = d1.squaredNorm();
  const double e = d2.squaredNorm();
  const double f = d2.dot(r);
  constexpr double kTiny = 1e-18;
  double s = 0.0;
  double t = 0.0;
  if (a <= kTiny && e <= kTiny) {
    return r.norm();
  }
  if (a <= kTiny) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= kTiny) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2);
      const double denom = a * e - b * b;
      s = denom > kTiny * a * e ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return (p0 + s * d1 - q0 - t * d2).norm();
}

double point_box_distance_local(const Eigen::Vector3d& p, const Eigen::Vector3d& h) {
  return (p.cwiseAbs() - h).cwiseMax(0.0).norm();
}

double segment_box_distance_local(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                  const Eigen::Vector3d& h) {
  const Eigen::Vector3d d = b - a;
  // Breakpoints: where a coordinate crosses +h or -h.
  std::array<double, 8> ts{};
  int n = 0;
  ts[n++] = 0.0;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(d[i]) < 1e-300) {
      continue;
    }
    for (double bound : {h[i], -h[i]}) {
      const double t = (bound - a[i]) / d[i];
      if (t > 0.0 && t < 1.0) {
        ts[n++] = t;
      }
    }
  }
  ts[n++] = 1.0;
  // Insertion sort: at most 8 values (and std::sort trips GCC 12's -Warray-bounds here).
  for (int i = 1; i < n; ++i) {
    const double v = ts[static_cast<std::size_t>(i)];
    int j = i - 1;
    while (j >= 0 && ts[static_cast<std::size_t>(j)] > v) {
      ts[static_cast<std::size_t>(j + 1)] = ts[static_cast<std::size_t>(j)];
      --j;
    }
    ts[static_cast<std::size_t>(j + 1)] = v;
  }

  double best = point_box_distance_local(a, h);
  best *= best;
  for (int k = 0; k + 1 < n; ++k) {
    const double t0 = ts[k];
    const double t1 = ts[k + 1];
    if (t1 - t0 <= 0.0) {
      continue;
    }
    const double tm = 0.5 * (t0 + t1);
    // On this piece each axis is either inside its slab (no contribution) or beyond one face.
    double qa = 0.0;
    double qb = 0.0;
    double qc = 0.0;
    for (int i = 0; i < 3; ++i) {
      const double v = a[i] + tm * d[i];
      double c = 0.0;
      if (v > h[i]) {
        c = a[i] - h[i];
      } else if (v < -h[i]) {
        c = a[i] + h[i];
      } else {
        continue;
      }
      qa += d[i] * d[i];
      qb += 2.0 * c * d[i];
      qc += c * c;
    }
    double t = t0;
    if (qa > 0.0) {
      t = std::clamp(-qb / (2.0 * qa), t0, t1);
    } else if (qb < 0.0) {
      t = t1;
    }
    best = std::min(best, std::max(0.0, (qa * t + qb) * t + qc));
    if (best == 0.0) {
      break;
    }
  }
  const double end = point_box_distance_local(b, h);
  return std::min(std::sqrt(best), end);
}

double segment_box_distance(const Eigen::Vector3d& a_world, const Eigen::Vector3d& b_world,
                            const Eigen::Isometry3d& T_world_box, const Eigen::Vector3d& h) {
  const Eigen::Matrix3d Rt = T_world_box.linear().transpose();
  const Eigen::Vector3d p = T_world_box.translation();
  return segment_box_distance_local(Rt * (a_world - p), Rt * (b_world - p), h);
}

}  // namespace labmm::planners::collision
