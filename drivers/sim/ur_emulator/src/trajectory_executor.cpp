#include "labmm/drivers/sim/ur_emulator/trajectory_executor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace labmm::drivers::sim {

namespace control = ur::control;
using control::TrajectoryResult;

namespace {
constexpr std::int32_t kMoveJ = 0;
constexpr std::int32_t kMoveLJoint = 7;
constexpr std::int32_t kMovePJoint = 8;
constexpr std::int32_t kSpline = 51;
constexpr int kCubic = 1;
constexpr int kQuintic = 2;
}  // namespace

void TrajectoryExecutor::start(std::int32_t points, const Joints& q) {
  active_ = true;
  streaming_ = false;
  points_left_ = points;
  consumed_ = 0;
  in_segment_ = false;
  waited_s_ = 0.0;
  hold_ = q;
  qd_ = {};
  qdd_ = {};
  failure_.clear();
}

void TrajectoryExecutor::stream_start(const Joints& q) {
  start(0, q);
  streaming_ = true;
  points_left_ = std::numeric_limits<std::int32_t>::max();
}

void TrajectoryExecutor::stream_end(std::int32_t total_points) {
  if (!active_ || !streaming_) {
    return;  // a stray STREAM_END changes nothing
  }
  streaming_ = false;
  points_left_ = std::max<std::int64_t>(0, total_points - consumed_);
}

std::optional<TrajectoryResult> TrajectoryExecutor::cancel() {
  if (!active_) {
    return std::nullopt;
  }
  active_ = false;
  queue_.clear();
  return TrajectoryResult::kCanceled;
}

std::optional<TrajectoryResult> TrajectoryExecutor::fail(std::string why) {
  failure_ = std::move(why);
  active_ = false;
  queue_.clear();
  return TrajectoryResult::kFailure;
}

bool TrajectoryExecutor::begin_segment(const control::TrajectoryPoint& p) {
  q0_ = hold_;
  q1_ = p.target;
  t_ = 0.0;
  const double T = p.duration_s;
  if (p.motion_type == kSpline) {
    const int type = static_cast<int>(std::lround(p.blend_radius_m));
    if ((type != kCubic && type != kQuintic) || !(T > 0.0)) {
      return false;
    }
    kind_ = type == kCubic ? Kind::kCubic : Kind::kQuintic;
    T_ = T;
    for (std::size_t j = 0; j < 6; ++j) {
      const double x0 = q0_[j], v0 = qd_[j], a0 = type == kQuintic ? qdd_[j] : 0.0;
      const double x1 = q1_[j], v1 = p.block2[j], a1 = type == kQuintic ? p.block3[j] : 0.0;
      auto& c = coef_[j];
      c = {};
      if (type == kCubic) {
        c[0] = x0;
        c[1] = v0;
        c[2] = (3.0 * (x1 - x0) - (2.0 * v0 + v1) * T) / (T * T);
        c[3] = (2.0 * (x0 - x1) + (v0 + v1) * T) / (T * T * T);
      } else {
        const double T2 = T * T, T3 = T2 * T, T4 = T3 * T, T5 = T4 * T;
        c[0] = x0;
        c[1] = v0;
        c[2] = a0 / 2.0;
        c[3] = (20.0 * (x1 - x0) - (8.0 * v1 + 12.0 * v0) * T - (3.0 * a0 - a1) * T2) / (2.0 * T3);
        c[4] = (30.0 * (x0 - x1) + (14.0 * v1 + 16.0 * v0) * T + (3.0 * a0 - 2.0 * a1) * T2) /
               (2.0 * T4);
        c[5] = (12.0 * (x1 - x0) - 6.0 * (v1 + v0) * T - (a0 - a1) * T2) / (2.0 * T5);
      }
    }
    qd_ = p.block2;
    qdd_ = type == kQuintic ? p.block3 : Joints{};
    return true;
  }
  if (p.motion_type != kMoveJ && p.motion_type != kMoveLJoint && p.motion_type != kMovePJoint) {
    return false;
  }
  kind_ = Kind::kProfile;
  qd_ = {};
  qdd_ = {};
  double d = 0.0;  // the leading joint's distance
  for (std::size_t j = 0; j < 6; ++j) {
    d = std::max(d, std::abs(q1_[j] - q0_[j]));
  }
  const double v = p.block3[0] > 0.0 ? p.block3[0] : kDefaultJointSpeedRadS;
  const double a = p.block3[1] > 0.0 ? p.block3[1] : kDefaultJointAccelRadS2;
  if (T > 0.0) {
    // The time given wins over v and a (movej's t): a symmetric trapezoid taking T.
    T_ = T;
    ta_ = T / 4.0;
  } else if (d <= 0.0) {
    T_ = 0.0;
    ta_ = 0.0;
  } else if (d < v * v / a) {
    ta_ = std::sqrt(d / a);  // v is never reached: a triangle
    T_ = 2.0 * ta_;
  } else {
    ta_ = v / a;
    T_ = d / v + ta_;
  }
  return true;
}

void TrajectoryExecutor::sample(double t, Joints& q) const {
  if (kind_ != Kind::kProfile) {
    for (std::size_t j = 0; j < 6; ++j) {
      const auto& c = coef_[j];
      q[j] = c[0] + t * (c[1] + t * (c[2] + t * (c[3] + t * (c[4] + t * c[5]))));
    }
    return;
  }
  double s = 1.0;
  if (T_ > 0.0 && t < T_) {
    // Trapezoid normalised to s(T) = 1: peak rate 1 / (T - ta).
    const double vmax = 1.0 / (T_ - ta_);
    const double acc = vmax / ta_;
    if (t < ta_) {
      s = 0.5 * acc * t * t;
    } else if (t < T_ - ta_) {
      s = 0.5 * vmax * ta_ + vmax * (t - ta_);
    } else {
      const double r = T_ - t;
      s = 1.0 - 0.5 * acc * r * r;
    }
  }
  for (std::size_t j = 0; j < 6; ++j) {
    q[j] = q0_[j] + (q1_[j] - q0_[j]) * s;
  }
}

std::optional<TrajectoryResult> TrajectoryExecutor::step(double dt, Joints& setpoint) {
  setpoint = hold_;
  if (!active_) {
    return std::nullopt;
  }
  if (!in_segment_) {
    if (points_left_ <= 0) {
      active_ = false;
      return TrajectoryResult::kSuccess;
    }
    if (queue_.empty()) {
      waited_s_ += dt;
      if (waited_s_ > kPointTimeoutS) {
        return fail("Receiving trajectory point failed!");
      }
      return std::nullopt;
    }
    const auto p = queue_.front();
    queue_.pop_front();
    --points_left_;
    ++consumed_;
    waited_s_ = 0.0;
    if (!begin_segment(p)) {
      return fail("trajectory point of motion type " + std::to_string(p.motion_type) +
                  " is not emulated");
    }
    in_segment_ = true;
  }
  t_ += dt;
  sample(std::min(t_, T_), setpoint);
  if (t_ >= T_ - 1e-12) {
    in_segment_ = false;
    hold_ = kind_ == Kind::kProfile ? q1_ : setpoint;
    setpoint = hold_;
    if (points_left_ <= 0) {
      active_ = false;
      return TrajectoryResult::kSuccess;
    }
  } else {
    hold_ = setpoint;
  }
  return std::nullopt;
}

}  // namespace labmm::drivers::sim
