// bench_grasp: grasp selection quality and cost.
//
// 200 seeded object poses on the lab table in front of the arm (x 0.55..0.75 m, y ±0.35 m, the
// object's face 0.03 m above the table top, any yaw, up to 5° of tilt). For each pose a dense grid
// over the family (yaw every 1° over one symmetry period, offset at 3 levels, tilt on an 11×11
// lattice inside the cone) × every IK branch gives the reference: the largest Yoshikawa
// manipulability with every constraint met. Figures:
//   grasp_within_2pct          selections within 2 % of the grid optimum, every constraint met
//   grasp_fixed_within_2pct    the same for the fixed (canonical) grasp on its best branch
//   grasp_within_5pct, grasp_fixed_within_5pct
//   grasp_ms_per_selection     CPU per selection (median of 5 rounds over the 200 poses)
//   grasp_evaluations_mean     evaluations per selection
// Usage: bench_grasp [--poses N] [--seed S] [--starts K] [--local-evals E] [--algorithm
// cobyla|bobyqa|sbplx]
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <numbers>
#include <vector>

#include "labmm/core/robot/forward_kinematics.hpp"
#include "labmm/core/robot/inverse_kinematics.hpp"
#include "labmm/core/robot/split_mix_rng.hpp"
#include "labmm/planners/grasp/grasp_selector.hpp"
#include "labmm/planners/grasp/table_clearance.hpp"

namespace robot = labmm::core::robot;
namespace grasp = labmm::planners::grasp;

namespace {

double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

robot::Pose object_pose(robot::SplitMixRng& rng) {
  robot::Pose T = robot::Pose::Identity();
  T.translation() = Eigen::Vector3d(rng.uniform(0.55, 0.75), rng.uniform(-0.35, 0.35), 0.33);
  const double tilt = rng.uniform(0.0, 5.0 * std::numbers::pi / 180.0);
  const double dir = rng.uniform(-std::numbers::pi, std::numbers::pi);
  T.rotate(Eigen::AngleAxisd(tilt, Eigen::Vector3d(std::cos(dir), std::sin(dir), 0.0)));
  T.rotate(Eigen::AngleAxisd(rng.uniform(-std::numbers::pi, std::numbers::pi),
                             Eigen::Vector3d::UnitZ()));
  return T;
}

// Every constraint, checked from scratch (not trusting the selector's bookkeeping).
bool constraints_met(const robot::ArmModel& model, const robot::ArmFrames& frames,
                     grasp::TableClearance& clearance, const grasp::GraspFamily& family,
                     const grasp::SelectorConfig& cfg, const robot::Pose& T_o,
                     const grasp::GraspChoice& c) {
  if (!c.ok() || !grasp::params_within(family, c.params, 1e-7)) return false;
  const robot::Pose T_tcp = grasp::grasp_pose(family, T_o, c.params);
  const robot::Pose fk = robot::fk_frame(model, frames, c.score.q_rad, robot::Frame::kTcp);
  if ((fk.matrix() - T_tcp.matrix()).cwiseAbs().maxCoeff() > 1e-6) return false;
  if (robot::singularity_margins(model, c.score.q_rad).min_normalised <
      cfg.constraints.singular_floor) {
    return false;
  }
  if (robot::joint_limit_margins(model, c.score.q_rad).minCoeff() < 0.0) return false;
  return clearance.clearance_m(c.score.q_rad) >= cfg.constraints.min_clearance_m - 1e-12;
}

struct GridResult {
  double best_manipulability = 0.0;  // 0: nothing feasible
};

GridResult grid_search(const robot::ArmModel& model, const robot::ArmFrames& frames,
                       grasp::TableClearance& clearance, const grasp::GraspFamily& f,
                       const grasp::SelectorConfig& cfg, const robot::Pose& T_o) {
  GridResult r;
  const robot::Pose T_tcp_flange = frames.T_flange_tcp.inverse(Eigen::Isometry);
  const int n_yaw = 180;
  const int n_tilt = 11;
  const double tol = f.tilt_tolerance_rad;
  for (int iy = 0; iy < n_yaw; ++iy) {
    for (int io = 0; io < 3; ++io) {
      for (int ix = 0; ix < n_tilt; ++ix) {
        for (int it = 0; it < n_tilt; ++it) {
          grasp::GraspParams p;
          p.yaw_rad = std::numbers::pi * iy / n_yaw;
          p.offset_m = f.offset_min_m + 0.5 * io * (f.offset_max_m - f.offset_min_m);
          p.tilt_x_rad = -tol + 2.0 * tol * ix / (n_tilt - 1);
          p.tilt_y_rad = -tol + 2.0 * tol * it / (n_tilt - 1);
          if (grasp::tilt_angle_rad(p) > tol) continue;
          const robot::IkSolutions sol =
              robot::solve_ik(model, grasp::grasp_pose(f, T_o, p) * T_tcp_flange);
          for (int k = 0; k < sol.count; ++k) {
            const grasp::ConfigScore s = grasp::score_configuration(
                model, sol.q[static_cast<std::size_t>(k)], nullptr, cfg.weights, cfg.constraints);
            if (s.failed != grasp::Infeasible::kNone || s.manipulability <= r.best_manipulability) {
              continue;
            }
            if (clearance.clearance_m(s.q_rad) < cfg.constraints.min_clearance_m) continue;
            r.best_manipulability = s.manipulability;
          }
        }
      }
    }
  }
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  int poses = 200;
  std::uint64_t seed = 1;
  grasp::SelectorConfig cfg;
  cfg.weights.distance = 0.0;  // no current configuration: rank by manipulability alone
  for (int i = 1; i + 1 < argc; i += 2) {
    if (std::strcmp(argv[i], "--poses") == 0) poses = std::atoi(argv[i + 1]);
    if (std::strcmp(argv[i], "--seed") == 0) seed = std::strtoull(argv[i + 1], nullptr, 10);
    if (std::strcmp(argv[i], "--starts") == 0) cfg.starts = std::atoi(argv[i + 1]);
    if (std::strcmp(argv[i], "--local-evals") == 0) cfg.local_evaluations = std::atoi(argv[i + 1]);
    if (std::strcmp(argv[i], "--yaw-step") == 0)
      cfg.prescreen_yaw_step_rad = std::atof(argv[i + 1]);
    if (std::strcmp(argv[i], "--algorithm") == 0) {
      if (std::strcmp(argv[i + 1], "bobyqa") == 0) cfg.algorithm = grasp::LocalAlgorithm::kBobyqa;
      if (std::strcmp(argv[i + 1], "sbplx") == 0) cfg.algorithm = grasp::LocalAlgorithm::kSbplx;
    }
  }
  const robot::ArmModel model = robot::ur5e_model();
  const robot::ArmFrames frames;
  grasp::TableClearance clearance(model, frames);
  const grasp::GraspFamily family = grasp::define_grasp(0.01, 0.05, 0.10);
  grasp::GraspSelector selector(model, frames, &clearance, cfg);

  robot::SplitMixRng rng(seed);
  std::vector<robot::Pose> T_objects;
  for (int i = 0; i < poses; ++i) T_objects.push_back(object_pose(rng));

  int within2 = 0, within5 = 0, fixed2 = 0, fixed5 = 0, grid_infeasible = 0, violations = 0;
  long evaluations = 0;
  double worst_ratio = 1e9;
  for (int i = 0; i < poses; ++i) {
    const robot::Pose& T_o = T_objects[static_cast<std::size_t>(i)];
    grasp::GraspRequest req;
    req.T_base_object = T_o;
    req.families = &family;
    req.family_count = 1;
    const grasp::GraspChoice c = selector.select(req);
    evaluations += c.evaluations;
    const GridResult g = grid_search(model, frames, clearance, family, cfg, T_o);
    const grasp::GraspChoice fixed = selector.evaluate(req, 0, grasp::GraspParams{});
    const bool met = constraints_met(model, frames, clearance, family, cfg, T_o, c);
    if (c.ok() && !met) ++violations;
    if (g.best_manipulability <= 0.0) {
      ++grid_infeasible;
      // Nothing feasible on the grid: a correct selector reports infeasible too (or finds one
      // the grid missed, which is still right as long as it meets the constraints).
      if (!c.ok() || met) {
        ++within2;
        ++within5;
      }
      if (!fixed.ok()) {
        ++fixed2;
        ++fixed5;
      }
      continue;
    }
    const double ratio = met ? c.score.manipulability / g.best_manipulability : 0.0;
    worst_ratio = std::min(worst_ratio, ratio);
    within2 += ratio >= 0.98 ? 1 : 0;
    within5 += ratio >= 0.95 ? 1 : 0;
    const double fixed_ratio =
        fixed.ok() ? fixed.score.manipulability / g.best_manipulability : 0.0;
    fixed2 += fixed_ratio >= 0.98 ? 1 : 0;
    fixed5 += fixed_ratio >= 0.95 ? 1 : 0;
    if (ratio < 0.98) {
      std::fprintf(stderr, "pose %d: ratio %.4f (status %s, branch %d)\n", i, ratio,
                   grasp::to_string(c.status), c.branch);
    }
  }

  // CPU per selection: 5 rounds over every pose, median round.
  std::vector<double> rounds;
  for (int r = 0; r < 5; ++r) {
    const double t0 = cpu_seconds();
    for (const robot::Pose& T_o : T_objects) {
      grasp::GraspRequest req;
      req.T_base_object = T_o;
      req.families = &family;
      req.family_count = 1;
      selector.select(req);
    }
    rounds.push_back((cpu_seconds() - t0) * 1e3 / poses);
  }
  std::sort(rounds.begin(), rounds.end());

  std::fprintf(stderr, "grid infeasible poses %d, constraint violations %d, worst ratio %.4f\n",
               grid_infeasible, violations, worst_ratio);
  std::printf("RESULT grasp_within_2pct %.4f fraction\n", static_cast<double>(within2) / poses);
  std::printf("RESULT grasp_within_5pct %.4f fraction\n", static_cast<double>(within5) / poses);
  std::printf("RESULT grasp_fixed_within_2pct %.4f fraction\n",
              static_cast<double>(fixed2) / poses);
  std::printf("RESULT grasp_fixed_within_5pct %.4f fraction\n",
              static_cast<double>(fixed5) / poses);
  std::printf("RESULT grasp_evaluations_mean %.1f evaluations\n",
              static_cast<double>(evaluations) / poses);
  std::printf("RESULT grasp_ms_per_selection %.4f ms\n", rounds[2]);
  return 0;
}
