#include "labmm/planners/motion/time_optimal_trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace labmm::planners::motion {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kTinyDerivative = 1e-9;

// The admissible constant s̈ over a grid cell: the acceleration bounds at both of its nodes, the
// far one at x + 2Δ·s̈ (x = ṡ² grows linearly along a cell of constant s̈).
void cell_range(const JointVector& dq0, const JointVector& ddq0, const JointVector& dq1,
                const JointVector& ddq1, double x, double delta, const JointVector& a, double& lo,
                double& hi) {
  lo = -kInf;
  hi = kInf;
  auto add = [&](double c, double offset, double limit) {
    // -limit <= c·u + offset <= limit
    if (std::abs(c) < kTinyDerivative) {
      if (std::abs(offset) > limit) {
        lo = kInf;  // infeasible at this x
        hi = -kInf;
      }
      return;
    }
    const double l = (-limit - offset) / c;
    const double h = (limit - offset) / c;
    lo = std::max(lo, std::min(l, h));
    hi = std::min(hi, std::max(l, h));
  };
  for (int j = 0; j < dq0.size(); ++j) {
    add(dq0[j], ddq0[j] * x, a[j]);
    add(dq1[j] + 2.0 * delta * ddq1[j], ddq1[j] * x, a[j]);
  }
}

// The largest x = ṡ² on the velocity limit curve: joint velocities, and the accelerations,
// which need an s̈ with L_i(x) <= U_j(x) for every pair of joints (all lines in x).
double max_x(const JointVector& dq, const JointVector& ddq, const JointVector& v,
             const JointVector& a) {
  double x = kInf;
  const int n = static_cast<int>(dq.size());
  for (int j = 0; j < n; ++j) {
    if (std::abs(dq[j]) >= kTinyDerivative) {
      x = std::min(x, (v[j] / dq[j]) * (v[j] / dq[j]));
    } else if (std::abs(ddq[j]) > kTinyDerivative) {
      x = std::min(x, a[j] / std::abs(ddq[j]));
    }
  }
  // For q'_j != 0 write the bounds as (c - ddq_j x)/dq_j with c = ±a_j: a lower bound L_i and an
  // upper bound U_j. L_i(x) <= U_j(x) is linear in x and holds at x = 0.
  for (int i = 0; i < n; ++i) {
    if (std::abs(dq[i]) < kTinyDerivative) {
      continue;
    }
    const double si = dq[i] > 0 ? 1.0 : -1.0;
    // L_i(x) = (-si·a_i - ddq_i x)/dq_i  ->  intercept li0, slope li1
    const double li0 = -si * a[i] / dq[i];
    const double li1 = -ddq[i] / dq[i];
    for (int j = 0; j < n; ++j) {
      if (j == i || std::abs(dq[j]) < kTinyDerivative) {
        continue;
      }
      const double sj = dq[j] > 0 ? 1.0 : -1.0;
      const double uj0 = sj * a[j] / dq[j];
      const double uj1 = -ddq[j] / dq[j];
      // li0 + li1 x <= uj0 + uj1 x   <=>   (li1 - uj1) x <= uj0 - li0 (> 0)
      const double slope = li1 - uj1;
      if (slope > 0.0) {
        x = std::min(x, (uj0 - li0) / slope);
      }
    }
  }
  return x;
}

}  // namespace

void TimeOptimalTrajectory::eval(const Segment& seg, double s, JointVector& q, JointVector& dq,
                                 JointVector& ddq) const {
  const double local = std::clamp(s - seg.s0, 0.0, seg.length);
  if (!seg.circular) {
    q = seg.a + seg.u * local;
    dq = seg.u;
    ddq.setZero();
    return;
  }
  const double phi = local / seg.radius;
  const double c = std::cos(phi);
  const double sn = std::sin(phi);
  q = seg.a + seg.radius * (seg.u * c + seg.y * sn);
  dq = -seg.u * sn + seg.y * c;
  ddq = -(seg.u * c + seg.y * sn) / seg.radius;
}

int TimeOptimalTrajectory::segment_index(double s) const {
  int lo = 0;
  int hi = static_cast<int>(segments_.size()) - 1;
  while (lo < hi) {
    const int mid = (lo + hi + 1) / 2;
    if (segments_[static_cast<std::size_t>(mid)].s0 <= s) {
      lo = mid;
    } else {
      hi = mid - 1;
    }
  }
  return lo;
}

bool TimeOptimalTrajectory::build(const Path& input, const TrajectoryLimits& limits) {
  segments_.clear();
  s_.clear();
  cell_segment_.clear();
  sd_.clear();
  t_.clear();
  if (input.empty() || !(limits.velocity_rad_s.array() > 0).all() ||
      !(limits.acceleration_rad_s2.array() > 0).all() || !(limits.grid_step_rad > 0.0)) {
    return false;
  }
  Path w;
  w.reserve(input.size());
  for (const JointVector& q : input) {
    if (w.empty() || (q - w.back()).norm() > 1e-12) {
      w.push_back(q);
    }
  }
  const JointVector vmax = limits.velocity_rad_s * limits.safety_factor;
  const JointVector amax = limits.acceleration_rad_s2 * limits.safety_factor;

  // 1. Segments: lines, and a tangent arc at each corner.
  std::vector<double> stops;  // arc lengths where the path must come to rest
  double s = 0.0;
  auto add_line = [&](const JointVector& from, const JointVector& to) {
    const double len = (to - from).norm();
    if (len <= 1e-12) {
      return;
    }
    Segment seg;
    seg.s0 = s;
    seg.length = len;
    seg.a = from;
    seg.u = (to - from) / len;
    segments_.push_back(seg);
    s += len;
  };
  JointVector prev_end = w.front();
  for (std::size_t i = 1; i + 1 < w.size(); ++i) {
    const JointVector d1 = w[i] - w[i - 1];
    const JointVector d2 = w[i + 1] - w[i];
    const JointVector u1 = d1.normalized();
    const JointVector u2 = d2.normalized();
    const double alpha = std::acos(std::clamp(u1.dot(u2), -1.0, 1.0));
    if (alpha < 1e-9) {
      continue;  // collinear: the line simply continues
    }
    const double half = 0.5 * alpha;
    double ell = std::min({0.5 * d1.norm(), 0.5 * d2.norm(),
                           limits.max_deviation_rad * std::sin(half) / (1.0 - std::cos(half))});
    const double radius = ell / std::tan(half);
    if (limits.max_deviation_rad <= 0.0 || alpha > 3.14159265358979323846 - 1e-6 || radius < 1e-9) {
      add_line(prev_end, w[i]);
      stops.push_back(s);
      prev_end = w[i];
      continue;
    }
    const JointVector start = w[i] - ell * u1;
    const JointVector centre = w[i] + (u2 - u1).normalized() * (radius / std::cos(half));
    add_line(prev_end, start);
    Segment arc;
    arc.circular = true;
    arc.s0 = s;
    arc.length = radius * alpha;
    arc.a = centre;
    arc.u = (start - centre).normalized();
    arc.y = u1;
    arc.radius = radius;
    segments_.push_back(arc);
    s += arc.length;
    prev_end = w[i] + ell * u2;
  }
  add_line(prev_end, w.back());

  if (segments_.empty()) {  // a single point: stay there
    Segment seg;
    seg.a = w.front();
    segments_.push_back(seg);
    s_ = {0.0};
    sd_ = {0.0};
    t_ = {0.0};
    return true;
  }

  // 2. The grid: uniform within each segment, so every segment boundary is a node.
  for (std::size_t k = 0; k < segments_.size(); ++k) {
    const Segment& seg = segments_[k];
    // On an arc the tangent turns by (cell / radius): keep that below 0.01 rad per cell.
    const double cell =
        seg.circular ? std::min(limits.grid_step_rad, 0.01 * seg.radius) : limits.grid_step_rad;
    const int cells = std::max(1, static_cast<int>(std::ceil(seg.length / cell)));
    for (int c = 0; c < cells; ++c) {
      s_.push_back(seg.s0 + seg.length * c / cells);
      cell_segment_.push_back(static_cast<int>(k));
    }
  }
  s_.push_back(s);
  const std::size_t n = s_.size();
  if (n < 2) {
    return false;  // unreachable (a segment gives two nodes); keeps the compiler's flow analysis
  }

  // Velocity limit curve at each node: the minimum over the segments on both sides.
  std::vector<double> xmax(n, kInf);
  JointVector q;
  JointVector dq;
  JointVector ddq;
  for (std::size_t k = 0; k + 1 < n; ++k) {
    const Segment& seg = segments_[static_cast<std::size_t>(cell_segment_[k])];
    eval(seg, s_[k], q, dq, ddq);
    xmax[k] = std::min(xmax[k], max_x(dq, ddq, vmax, amax));
    eval(seg, s_[k + 1], q, dq, ddq);
    xmax[k + 1] = std::min(xmax[k + 1], max_x(dq, ddq, vmax, amax));
    if (k == 0) {
      xmax[k] = 0.0;  // at rest at the start
    }
    if (k + 2 == n) {
      xmax[k + 1] = 0.0;  // and at the end
    }
  }

  for (double stop : stops) {
    const auto it = std::lower_bound(s_.begin(), s_.end(), stop - 1e-12);
    if (it != s_.end()) {
      xmax[static_cast<std::size_t>(it - s_.begin())] = 0.0;
    }
  }

  // 3. Backward pass at maximum deceleration from the end, forward at maximum acceleration.
  std::vector<double> back(n, 0.0);
  JointVector dq1;
  JointVector ddq1;
  for (std::size_t k = n - 1; k-- > 0;) {
    // The largest x at s_k from which some admissible s̈ keeps x_{k+1} within back[k+1]:
    // lo(x) is convex and hi(x) concave in x, so the admissible x form an interval [0, x*]
    // found by bisection. Capping by the limit curve alone would let the profile follow a part
    // of the curve that cannot be tracked (where K&S place their switching points).
    const Segment& seg = segments_[static_cast<std::size_t>(cell_segment_[k])];
    eval(seg, s_[k], q, dq, ddq);
    eval(seg, s_[k + 1], q, dq1, ddq1);
    const double delta = s_[k + 1] - s_[k];
    auto admissible = [&](double xk) {
      double lo = 0.0;
      double hi = 0.0;
      cell_range(dq, ddq, dq1, ddq1, xk, delta, amax, lo, hi);
      return lo <= hi && xk + 2.0 * delta * lo <= back[k + 1];
    };
    double top = std::min(xmax[k], 1e12);
    if (!seg.circular) {
      // On a line q'' = 0: the s̈ range does not depend on x, the bound is closed-form.
      double lo = 0.0;
      double hi = 0.0;
      cell_range(dq, ddq, dq1, ddq1, 0.0, delta, amax, lo, hi);
      back[k] = std::max(0.0, std::min(top, back[k + 1] - 2.0 * delta * lo));
      continue;
    }
    if (admissible(top)) {
      back[k] = top;
      continue;
    }
    double ok = 0.0;
    for (int it = 0; it < 48; ++it) {
      const double mid = 0.5 * (ok + top);
      if (admissible(mid)) {
        ok = mid;
      } else {
        top = mid;
      }
    }
    back[k] = ok;
  }
  std::vector<double> x(n, 0.0);
  for (std::size_t k = 0; k + 1 < n; ++k) {
    const Segment& seg = segments_[static_cast<std::size_t>(cell_segment_[k])];
    eval(seg, s_[k], q, dq, ddq);
    eval(seg, s_[k + 1], q, dq1, ddq1);
    double lo = 0.0;
    double hi = 0.0;
    const double delta = s_[k + 1] - s_[k];
    cell_range(dq, ddq, dq1, ddq1, x[k], delta, amax, lo, hi);
    x[k + 1] = std::max(0.0, std::min(back[k + 1], x[k] + 2.0 * delta * hi));
  }

  sd_.resize(n);
  t_.resize(n);
  t_[0] = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    sd_[k] = std::sqrt(x[k]);
    if (k > 0) {
      const double v = sd_[k - 1] + sd_[k];
      t_[k] = t_[k - 1] + (v > 0.0 ? 2.0 * (s_[k] - s_[k - 1]) / v : 0.0);
    }
  }
  return true;
}

JointVector TimeOptimalTrajectory::position_at(double s_rad) const {
  JointVector q;
  JointVector dq;
  JointVector ddq;
  eval(segments_[static_cast<std::size_t>(segment_index(s_rad))], s_rad, q, dq, ddq);
  return q;
}

TrajectorySample TimeOptimalTrajectory::sample(double t_s) const {
  TrajectorySample out;
  if (t_.empty()) {
    return out;
  }
  const double t = std::clamp(t_s, 0.0, t_.back());
  out.t_s = t;
  if (s_.size() < 2) {
    out.q_rad = segments_.front().a;
    return out;
  }
  auto it = std::upper_bound(t_.begin(), t_.end(), t);
  std::size_t k = it == t_.begin() ? 0 : static_cast<std::size_t>(it - t_.begin()) - 1;
  k = std::min(k, s_.size() - 2);
  const double delta = s_[k + 1] - s_[k];
  const double u = (sd_[k + 1] * sd_[k + 1] - sd_[k] * sd_[k]) / (2.0 * delta);
  const double tau = t - t_[k];
  const double s = std::clamp(s_[k] + sd_[k] * tau + 0.5 * u * tau * tau, s_[k], s_[k + 1]);
  const double sd = std::max(0.0, sd_[k] + u * tau);
  JointVector dq;
  JointVector ddq;
  eval(segments_[static_cast<std::size_t>(cell_segment_[k])], s, out.q_rad, dq, ddq);
  out.qd_rad_s = dq * sd;
  out.qdd_rad_s2 = dq * u + ddq * (sd * sd);
  return out;
}

std::vector<TrajectorySample> TimeOptimalTrajectory::sample_uniform(double period_s) const {
  std::vector<TrajectorySample> out;
  const double T = duration_s();
  const auto count = static_cast<std::size_t>(std::floor(T / period_s));
  out.reserve(count + 2);
  for (std::size_t i = 0; i <= count; ++i) {
    out.push_back(sample(static_cast<double>(i) * period_s));
  }
  if (out.empty() || out.back().t_s < T) {
    out.push_back(sample(T));
  }
  return out;
}

}  // namespace labmm::planners::motion
