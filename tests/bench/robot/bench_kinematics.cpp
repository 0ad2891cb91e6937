// bench_kinematics: labmm's FK and all-branch analytic IK, and on the same poses KDL's FK and its
// numeric IK (ChainIkSolverPos_LMA, seeded 0.3 rad from the answer, as a tracking controller
// would seed it). Prints RESULT lines last.
//
//   build/bin/bench_kinematics [poses] [seed]
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_lma.hpp>
#include <kdl/frames.hpp>
#include <kdl/jntarray.hpp>
#include <vector>

#include "labmm/core/robot/calibrated_model.hpp"
#include "labmm/core/robot/dh_model.hpp"
#include "labmm/core/robot/forward_kinematics.hpp"
#include "labmm/core/robot/inverse_kinematics.hpp"
#include "labmm/core/robot/split_mix_rng.hpp"

namespace robot = labmm::core::robot;
using Clock = std::chrono::steady_clock;

namespace {

double ns_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::nano>(Clock::now() - t0).count();
}

double minimum(const std::vector<double>& v) {
  return *std::min_element(v.begin(), v.end());
}

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

// Keeps results observable so the optimiser cannot drop the calls.
volatile double g_sink = 0.0;

KDL::Chain kdl_chain(const robot::ArmModel& m) {
  KDL::Chain chain;
  for (std::size_t i = 0; i < robot::kDof; ++i) {
    chain.addSegment(
        KDL::Segment(KDL::Joint(KDL::Joint::RotZ),
                     KDL::Frame::DH(m.dh.a_m[i], m.dh.alpha_rad[i], m.dh.d_m[i], 0.0)));
  }
  return chain;
}

KDL::Frame to_kdl(const robot::Pose& T) {
  KDL::Frame f;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) f.M(r, c) = T.linear()(r, c);
    f.p[r] = T.translation()[r];
  }
  return f;
}

}  // namespace

int main(int argc, char** argv) {
  const std::size_t n_poses = argc > 1 ? std::strtoull(argv[1], nullptr, 10) : 20000;
  const std::uint64_t seed = argc > 2 ? std::strtoull(argv[2], nullptr, 10) : 1;
  const robot::ArmModel model = robot::ur5e_model();
  robot::SplitMixRng rng(seed);
  std::vector<robot::Joints> qs(n_poses);
  std::vector<robot::Pose> poses(n_poses);
  for (std::size_t k = 0; k < n_poses; ++k) {
    for (int i = 0; i < robot::kDof; ++i) qs[k][i] = rng.uniform(-M_PI, M_PI);
    poses[k] = robot::fk_flange(model, qs[k]);
  }

  // labmm FK and IK: batches of 32 calls, the per-call time of each batch, median over batches.
  constexpr std::size_t kBatch = 32;
  std::vector<double> fk_ns;
  std::vector<double> ik_ns;
  std::vector<double> ikc_ns;
  const robot::ArmModel cal = robot::calibrated_model(model, [] {
    robot::DhCalibration c;
    c.delta_a_m = {0.0, 0.0012, -0.0008, 0.0, 0.0, 0.0};
    c.delta_d_m = {0.0003, 0.0, 0.0, -0.0005, 0.0002, 0.0};
    c.delta_theta_rad = {0.0, 0.001, -0.0015, 0.0005, 0.0, 0.0};
    c.delta_alpha_rad = {0.0005, 0.0, 0.0, -0.0003, 0.0004, 0.0};
    return c;
  }());
  for (int rep = 0; rep < 3; ++rep) {
    for (std::size_t b = 0; b + kBatch <= n_poses; b += kBatch) {
      auto t0 = Clock::now();
      for (std::size_t k = b; k < b + kBatch; ++k)
        g_sink = g_sink + robot::fk_flange(model, qs[k])(0, 3);
      fk_ns.push_back(ns_since(t0) / kBatch);
      t0 = Clock::now();
      for (std::size_t k = b; k < b + kBatch; ++k) {
        g_sink = g_sink + robot::solve_ik(model, poses[k], qs[k][5]).q[0][0];
      }
      ik_ns.push_back(ns_since(t0) / kBatch);
    }
  }
  for (std::size_t b = 0; b + kBatch <= std::min<std::size_t>(n_poses, 4096); b += kBatch) {
    const auto t0 = Clock::now();
    for (std::size_t k = b; k < b + kBatch; ++k) {
      g_sink = g_sink + robot::solve_ik_calibrated(cal, model, poses[k], qs[k][5]).q[0][0];
    }
    ikc_ns.push_back(ns_since(t0) / kBatch);
  }

  // Tracking on the calibrated arm: one branch refined from the previous cycle's output (here
  // the answer moved by 2 mrad per joint, a 500 Hz step at about 1 rad/s).
  std::vector<double> track_ns;
  robot::SplitMixRng track_rng(seed + 7);
  for (std::size_t b = 0; b + kBatch <= std::min<std::size_t>(n_poses, 8192); b += kBatch) {
    std::array<robot::Joints, kBatch> start;
    std::array<robot::Pose, kBatch> target;
    for (std::size_t k = 0; k < kBatch; ++k) {
      target[k] = robot::fk_flange(cal, qs[b + k]);
      for (int i = 0; i < robot::kDof; ++i) {
        start[k][i] = qs[b + k][i] + track_rng.uniform(-0.002, 0.002);
      }
    }
    const auto t0 = Clock::now();
    for (std::size_t k = 0; k < kBatch; ++k) {
      g_sink =
          g_sink + static_cast<double>(robot::refine_ik_calibrated(cal, target[k], start[k], 4));
    }
    track_ns.push_back(ns_since(t0) / kBatch);
  }

  // Round trip off singularities (the thresholds of tests/unit/robot/ik_round_trip_test.cpp).
  std::size_t off_singular = 0;
  std::size_t recovered = 0;
  for (std::size_t k = 0; k < n_poses; ++k) {
    const auto& q = qs[k];
    const double shoulder = model.dh.a_m[1] * std::cos(q[1]) +
                            model.dh.a_m[2] * std::cos(q[1] + q[2]) +
                            model.dh.d_m[4] * std::sin(q[1] + q[2] + q[3]);
    if (std::abs(std::sin(q[2])) < 1e-3 || std::abs(std::sin(q[4])) < 1e-3 ||
        std::abs(shoulder) < 1e-3) {
      continue;
    }
    ++off_singular;
    const auto s = robot::solve_ik(model, poses[k], q[5]);
    for (int b = 0; b < s.count; ++b) {
      double worst = 0.0;
      for (int i = 0; i < robot::kDof; ++i) {
        worst = std::max(worst,
                         std::abs(robot::wrap_to_pi(s.q[static_cast<std::size_t>(b)][i] - q[i])));
      }
      if (worst < 1e-7) {
        ++recovered;
        break;
      }
    }
  }

  // KDL on the same poses.
  const KDL::Chain chain = kdl_chain(model);
  KDL::ChainFkSolverPos_recursive kdl_fk(chain);
  // Equal weights on position and rotation and a tight tolerance (E = |Δx|² < 1e-12, so about
  // 1e-6 m / rad): KDL's defaults (rotation weighted 0.01, E < 1e-5) accept millimetre errors.
  Eigen::Matrix<double, 6, 1> weights = Eigen::Matrix<double, 6, 1>::Ones();
  KDL::ChainIkSolverPos_LMA kdl_ik(chain, weights, 1e-12, 500);
  std::vector<double> kdl_fk_ns;
  std::vector<double> kdl_ik_ns;
  KDL::JntArray qk(robot::kDof);
  KDL::JntArray q_init(robot::kDof);
  KDL::JntArray q_out(robot::kDof);
  for (std::size_t b = 0; b + kBatch <= n_poses; b += kBatch) {
    const auto t0 = Clock::now();
    for (std::size_t k = b; k < b + kBatch; ++k) {
      for (unsigned i = 0; i < robot::kDof; ++i) qk(i) = qs[k][static_cast<int>(i)];
      KDL::Frame f;
      kdl_fk.JntToCart(qk, f);
      g_sink = g_sink + f.p[0];
    }
    kdl_fk_ns.push_back(ns_since(t0) / kBatch);
  }
  const std::size_t n_kdl = std::min<std::size_t>(n_poses, 5000);
  std::size_t kdl_ok = 0;
  robot::SplitMixRng seed_rng(seed + 99);
  for (std::size_t k = 0; k < n_kdl; ++k) {
    for (unsigned i = 0; i < robot::kDof; ++i) {
      q_init(i) = qs[k][static_cast<int>(i)] + seed_rng.uniform(-0.3, 0.3);
    }
    const KDL::Frame target = to_kdl(poses[k]);
    const auto t0 = Clock::now();
    const int rc = kdl_ik.CartToJnt(q_init, target, q_out);
    kdl_ik_ns.push_back(ns_since(t0));
    KDL::Frame reached;
    kdl_fk.JntToCart(q_out, reached);
    if (rc >= 0 && KDL::Equal(reached, target, 1e-5)) ++kdl_ok;  // 1e-5: a margin over 1e-6
  }

  const double fk = median(fk_ns);
  const double ik = median(ik_ns);
  const double kfk = median(kdl_fk_ns);
  const double kik = median(kdl_ik_ns);
  std::fprintf(stderr, "poses %zu (KDL IK on the first %zu), sink %g\n", n_poses, n_kdl,
               static_cast<double>(g_sink));
  // The minimum batch is the figure least disturbed by other processes on a shared machine.
  std::printf("RESULT fk_ns_min %.1f ns\n", minimum(fk_ns));
  std::printf("RESULT ik_all_branches_ns_min %.1f ns\n", minimum(ik_ns));
  std::printf("RESULT fk_ns_p50 %.1f ns\n", fk);
  std::printf("RESULT ik_all_branches_ns_p50 %.1f ns\n", ik);
  std::printf("RESULT ik_calibrated_all_branches_ns_p50 %.1f ns\n", median(ikc_ns));
  std::printf("RESULT ik_calibrated_track_ns_p50 %.1f ns\n", median(track_ns));
  std::printf(
      "RESULT ik_round_trip_success %.6f fraction\n",
      off_singular > 0 ? static_cast<double>(recovered) / static_cast<double>(off_singular) : 0.0);
  std::printf("RESULT kdl_fk_ns_p50 %.1f ns\n", kfk);
  std::printf("RESULT fk_vs_kdl_speed_ratio %.4f x\n", fk / kfk);
  std::printf("RESULT kdl_ik_lma_ns_p50 %.1f ns\n", kik);
  std::printf("RESULT kdl_ik_lma_success %.4f fraction\n",
              static_cast<double>(kdl_ok) / static_cast<double>(n_kdl));
  std::printf("RESULT ik_vs_kdl_speed_ratio %.5f x\n", ik / kik);
  return 0;
}
