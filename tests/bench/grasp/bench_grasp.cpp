// bench_grasp: grasp selection quality and cost in planners/collision's lab scene.
//
// 200 seeded object poses on the lab table in front of the arm (x 0.55..0.75 m, y ±0.35 m, the
// object's face 0.03 m above the table top, any yaw, up to 5° of tilt; poses whose 6 cm footprint
// would overlap an instrument are drawn again, so objects stand beside the balance and the
// hotplate, not in them). The clearance is SceneClearance: planners/collision's capsules and the
// planner's scene, the fingers exempt against the table under the object, bounded at 5 cm. For
// each pose a dense grid over the family (yaw every 0.5° over one symmetry period, offset at 5
// levels, tilt on a 13×13 lattice inside the cone) × every IK branch, its clearance from two plain
// ArmCollisionCheckers (not the SceneClearance under test), gives the reference: the largest
// Yoshikawa manipulability with every constraint met. A choice counts only when every constraint
// holds when checked again from scratch, the clearance with the same checker pair. Figures:
//   grasp_within_2pct          selections within 2 % of the grid optimum, every constraint met
//   grasp_fixed_within_2pct    the same for the fixed (canonical) grasp on its best branch
//   grasp_within_5pct, grasp_fixed_within_5pct
//   grasp_ms_per_selection     CPU per selection (median of 5 rounds over the 200 poses)
//   grasp_evaluations_mean, grasp_clearance_queries_mean   per selection
//   grasp_multistart_peer_*    the plain multistart (8 branches × 3 starts × 40 COBYLA
//                              evaluations, issue 9's throwaway scheme), same objective and data,
//                              and the selector's set-up (once per selection, one NLopt object)
//   grasp_vs_multistart_time_ratio  CPU per selection, ours / the peer's (below 1: faster)
//   grasp_multistart_peer_evaluate_setup_ms_per_selection, grasp_vs_multistart_evaluate_setup_
//   time_ratio                 the peer as first measured (evaluate() and its set-up on every
//                              evaluation), same run
//   grasp_within_2pct_of_old_grid  against the old reference (1°, 3 offsets, 11×11, screened with
//                              SceneClearance); grasp_reference_above_old_grid_poses: poses where
//                              the new reference found a better optimum
// Where the time goes, on the configurations the selector actually queried (same run):
//   grasp_clearance_us_checker     ArmCollisionChecker::clearance() twice (the full arm against the
//                                  scene without the table, the arm without fingers against the
//                                  table): every capsule × object, FCL distance for the flask
//   grasp_clearance_us_checker_without_mesh  the same with the flask removed (FCL's share)
//   grasp_clearance_us_unbounded   SceneClearance without the bound (cull by the best so far)
//   grasp_clearance_us             SceneClearance as used (bounded at 5 cm)
//   grasp_ms_per_selection_checker the selection with the checker pair as its clearance
//   grasp_ms_per_selection_no_scene the selection with no clearance at all (IK + scoring + NLopt)
// Usage: bench_grasp [--poses N] [--seed S] [--starts K] [--local-evals E] [--reach M]
// [--algorithm cobyla|bobyqa|sbplx]
#include <nlopt.h>
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "labmm/core/robot/forward_kinematics.hpp"
#include "labmm/core/robot/inverse_kinematics.hpp"
#include "labmm/core/robot/split_mix_rng.hpp"
#include "labmm/planners/collision/arm_collision_checker.hpp"
#include "labmm/planners/collision/robot_link_frames.hpp"
#include "labmm/planners/collision/scene.hpp"
#include "labmm/planners/grasp/grasp_selector.hpp"
#include "labmm/planners/grasp/scene_clearance.hpp"

namespace robot = labmm::core::robot;
namespace grasp = labmm::planners::grasp;
namespace col = labmm::planners::collision;

namespace {

double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// True when a 6 cm square footprint from the table top to the object's face at p overlaps a scene
// object other than the table (an instrument).
bool overlaps_instrument(const col::Scene& scene, const Eigen::Vector3d& p) {
  const col::Aabb foot{Eigen::Vector3d(p.x() - 0.03, p.y() - 0.03, 0.301),
                       Eigen::Vector3d(p.x() + 0.03, p.y() + 0.03, p.z())};
  for (const col::SceneObject& o : scene.objects) {
    if (o.name == "table_top") continue;
    const col::CollisionWorld w(col::Scene{"", {o}});
    if (w.object_aabb(0).overlaps(foot)) return true;
  }
  return false;
}

robot::Pose object_pose(robot::SplitMixRng& rng, const col::Scene& scene) {
  robot::Pose T = robot::Pose::Identity();
  do {
    T.translation() = Eigen::Vector3d(rng.uniform(0.55, 0.75), rng.uniform(-0.35, 0.35), 0.33);
  } while (overlaps_instrument(scene, T.translation()));
  const double tilt = rng.uniform(0.0, 5.0 * std::numbers::pi / 180.0);
  const double dir = rng.uniform(-std::numbers::pi, std::numbers::pi);
  T.rotate(Eigen::AngleAxisd(tilt, Eigen::Vector3d(std::cos(dir), std::sin(dir), 0.0)));
  T.rotate(Eigen::AngleAxisd(rng.uniform(-std::numbers::pi, std::numbers::pi),
                             Eigen::Vector3d::UnitZ()));
  return T;
}

// The grasp clearance from plain ArmCollisionCheckers and nothing of SceneClearance: the full arm
// against the scene without the support (the table top), the arm without its fingers against the
// support alone (both without self pairs), and the arm against an empty scene (self-clearance,
// credited with the 5 mm margin unless in contact, as SceneClearance does). Also the "before"
// clearance of the timing figures: every capsule against every object, FCL for the flask.
class CheckerClearance final : public grasp::ClearanceModel {
 public:
  CheckerClearance(const col::Scene& scene, const std::string& support,
                   const col::ArmCapsuleModel& arm, const col::LinkFrameSource& frames,
                   double self_credit_m)
      : rest_(without(scene, support, false)),
        under_(without(scene, support, true)),
        empty_(col::Scene{}),
        full_(capsules(arm, true)),
        body_(capsules(arm, false)),
        a_(rest_, full_, frames),
        b_(under_, body_, frames),
        self_(empty_, arm, frames),
        credit_(self_credit_m) {}

  double clearance_m(const robot::Joints& q) override {
    const double self = self_.clearance(q);
    return std::min({a_.clearance(q), b_.clearance(q), self > 0.0 ? self + credit_ : 0.0});
  }

 private:
  static col::Scene without(const col::Scene& scene, const std::string& support, bool keep) {
    col::Scene out;
    for (const col::SceneObject& o : scene.objects) {
      if ((o.name == support) == keep) out.objects.push_back(o);
    }
    return out;
  }
  // All on one link: the checker then tests no self pairs.
  static col::ArmCapsuleModel capsules(const col::ArmCapsuleModel& arm, bool fingers) {
    std::vector<col::LinkCapsule> c;
    for (int i = 0; i < arm.capsule_count(); ++i) {
      col::LinkCapsule k = arm.capsule(i);
      if (!fingers && k.name.substr(0, 6) == "finger") continue;
      k.link = 0;
      c.push_back(k);
    }
    return col::ArmCapsuleModel(c);
  }
  col::CollisionWorld rest_;
  col::CollisionWorld under_;
  col::CollisionWorld empty_;
  col::ArmCapsuleModel full_;
  col::ArmCapsuleModel body_;
  col::ArmCollisionChecker a_;
  col::ArmCollisionChecker b_;
  col::ArmCollisionChecker self_;
  double credit_;
};

// Counts the clearance queries and keeps the first configurations queried (for the timing).
class RecordingClearance final : public grasp::ClearanceModel {
 public:
  explicit RecordingClearance(grasp::ClearanceModel& inner) : inner_(&inner) {
    kept.reserve(kKeep);
  }
  void set_object(const robot::Pose& T) override { inner_->set_object(T); }
  double clearance_m(const robot::Joints& q) override {
    ++queries;
    if (kept.size() < kKeep) kept.push_back(q);
    return inner_->clearance_m(q);
  }
  static constexpr std::size_t kKeep = 20000;
  long queries = 0;
  std::vector<robot::Joints> kept;

 private:
  grasp::ClearanceModel* inner_;
};

// Every constraint, checked from scratch (not trusting the selector's bookkeeping).
bool constraints_met(const robot::ArmModel& model, const robot::ArmFrames& frames,
                     grasp::ClearanceModel& clearance, const grasp::GraspFamily& family,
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

// The grid's density: yaw steps over the half turn, offset levels, tilt lattice per axis.
struct GridDensity {
  int yaw = 180;
  int offset = 3;
  int tilt = 11;
};

// The grid's optimum: every grid point × IK branch that passes the cheap checks (reach, joint
// limits, singularity floor) is scored, then the clearance is asked in decreasing manipulability
// until one is clear — the same optimum as checking every candidate, with the expensive checker
// queried only for candidates better than it.
GridResult grid_search(const robot::ArmModel& model, const robot::ArmFrames& frames,
                       grasp::ClearanceModel& clearance, const grasp::GraspFamily& f,
                       const grasp::SelectorConfig& cfg, const robot::Pose& T_o,
                       const GridDensity& density, grasp::ClearanceModel* prefilter = nullptr) {
  GridResult r;
  clearance.set_object(T_o);
  if (prefilter != nullptr) prefilter->set_object(T_o);
  const robot::Pose T_tcp_flange = frames.T_flange_tcp.inverse(Eigen::Isometry);
  const int n_yaw = density.yaw;
  const int n_offset = density.offset;
  const int n_tilt = density.tilt;
  const double tol = f.tilt_tolerance_rad;
  const auto params_at = [&](int index) {
    const int it = index % n_tilt;
    const int ix = (index / n_tilt) % n_tilt;
    const int io = (index / (n_tilt * n_tilt)) % n_offset;
    const int iy = index / (n_tilt * n_tilt * n_offset);
    grasp::GraspParams p;
    p.yaw_rad = std::numbers::pi * iy / n_yaw;
    p.offset_m = f.offset_min_m + io * (f.offset_max_m - f.offset_min_m) / (n_offset - 1);
    p.tilt_x_rad = -tol + 2.0 * tol * ix / (n_tilt - 1);
    p.tilt_y_rad = -tol + 2.0 * tol * it / (n_tilt - 1);
    return p;
  };
  struct Candidate {
    double manipulability;
    int index;
    int solution;
  };
  std::vector<Candidate> candidates;
  const int points = n_yaw * n_offset * n_tilt * n_tilt;
  for (int index = 0; index < points; ++index) {
    const grasp::GraspParams p = params_at(index);
    if (grasp::tilt_angle_rad(p) > tol) continue;
    const robot::IkSolutions sol =
        robot::solve_ik(model, grasp::grasp_pose(f, T_o, p) * T_tcp_flange);
    for (int k = 0; k < sol.count; ++k) {
      const grasp::ConfigScore s = grasp::score_configuration(
          model, sol.q[static_cast<std::size_t>(k)], nullptr, cfg.weights, cfg.constraints);
      if (s.failed == grasp::Infeasible::kNone) candidates.push_back({s.manipulability, index, k});
    }
  }
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) {
    return a.manipulability > b.manipulability;
  });
  for (const Candidate& c : candidates) {
    const robot::IkSolutions sol =
        robot::solve_ik(model, grasp::grasp_pose(f, T_o, params_at(c.index)) * T_tcp_flange);
    const grasp::ConfigScore s = grasp::score_configuration(
        model, sol.q[static_cast<std::size_t>(c.solution)], nullptr, cfg.weights, cfg.constraints);
    // The prefilter sees a subset of the scene (the checker pair without the mesh), so its
    // clearance is never below the full one: a collision there is a collision here.
    if (prefilter != nullptr && prefilter->clearance_m(s.q_rad) < cfg.constraints.min_clearance_m) {
      continue;
    }
    if (clearance.clearance_m(s.q_rad) < cfg.constraints.min_clearance_m) continue;
    r.best_manipulability = s.manipulability;
    break;
  }
  return r;
}

// The peer: the plain multistart of issue 9's throwaway measurement: for each of the 8 branches,
// 3 seeded yaw starts (tilt 0, offset 0), LN_COBYLA with 40 evaluations each, same objective and
// constraints. It gets the selector's set-up: the object handed to the clearance and the TCP to
// flange transform once per selection, one NLopt object for the whole run (the selector keeps its
// own in its Impl), and each evaluation is what the selector's is — IK, the branch's solution
// scored (score_configuration), the clearance when the cheap checks pass. Only the choice is
// composed into poses, once, at the end (evaluate()), as the selector publishes once.
class MultistartPeer {
 public:
  MultistartPeer(const robot::ArmModel& model, const robot::ArmFrames& frames,
                 grasp::ClearanceModel* clearance, const grasp::SelectorConfig& cfg)
      : model_(&model),
        clearance_(clearance),
        cfg_(cfg),
        T_tcp_flange_(frames.T_flange_tcp.inverse(Eigen::Isometry)),
        opt_(nlopt_create(NLOPT_LN_COBYLA, 4)) {
    const double tol[3] = {1e-6, 1e-6, 1e-9};
    nlopt_set_max_objective(opt_, objective, this);
    nlopt_add_inequality_mconstraint(opt_, 3, constraints, this, tol);
    nlopt_set_maxeval(opt_, 40);
  }
  ~MultistartPeer() { nlopt_destroy(opt_); }
  MultistartPeer(const MultistartPeer&) = delete;
  MultistartPeer& operator=(const MultistartPeer&) = delete;

  grasp::GraspChoice select(grasp::GraspSelector& publisher, const grasp::GraspRequest& req,
                            std::uint64_t seed) {
    const grasp::GraspFamily& f = req.families[0];
    family_ = &f;
    T_o_ = req.T_base_object;
    if (clearance_ != nullptr) clearance_->set_object(T_o_);
    robot::SplitMixRng rng(seed);
    const double t = f.tilt_tolerance_rad;
    const double dx[4] = {0.3, 0.005, t / 3, t / 3};
    nlopt_set_initial_step(opt_, dx);
    bool found = false;
    double best_objective = 0.0;
    grasp::GraspParams best_params{};
    int best_branch = -1;
    for (int b = 0; b < 8; ++b) {
      for (int k = 0; k < 3; ++k) {
        double x[4] = {rng.uniform(0.0, std::numbers::pi), 0.0, 0.0, 0.0};
        const double lb[4] = {x[0] - std::numbers::pi / 2, f.offset_min_m, -t, -t};
        const double ub[4] = {x[0] + std::numbers::pi / 2, f.offset_max_m, t, t};
        nlopt_set_lower_bounds(opt_, lb);
        nlopt_set_upper_bounds(opt_, ub);
        branch_ = b;
        have_last_ = false;
        run_found_ = false;
        nlopt_srand(seed);
        double fopt = 0.0;
        nlopt_optimize(opt_, x, &fopt);
        if (run_found_ && (!found || run_best_.objective > best_objective)) {
          found = true;
          best_objective = run_best_.objective;
          best_params = run_best_params_;
          best_branch = b;
        }
      }
    }
    if (!found) return grasp::GraspChoice{};
    return publisher.evaluate(req, 0, best_params, best_branch);
  }

 private:
  void eval(const double* x) {
    if (have_last_ && std::memcmp(last_x_, x, sizeof last_x_) == 0) return;
    std::memcpy(last_x_, x, sizeof last_x_);
    have_last_ = true;
    const grasp::GraspParams p{x[0], x[1], x[2], x[3]};
    last_ok_ = false;
    const robot::IkSolutions sol =
        robot::solve_ik(*model_, grasp::grasp_pose(*family_, T_o_, p) * T_tcp_flange_);
    for (int k = 0; k < sol.count; ++k) {
      const robot::Joints& q = sol.q[static_cast<std::size_t>(k)];
      if (grasp::branch_of(*model_, q) != branch_) continue;
      last_ = grasp::score_configuration(*model_, q, nullptr, cfg_.weights, cfg_.constraints);
      last_clearance_ = std::numeric_limits<double>::infinity();
      if (last_.failed == grasp::Infeasible::kNone && clearance_ != nullptr) {
        last_clearance_ = clearance_->clearance_m(last_.q_rad);
        if (last_clearance_ < cfg_.constraints.min_clearance_m) {
          last_.failed = grasp::Infeasible::kCollision;
        }
      }
      last_ok_ = last_.failed == grasp::Infeasible::kNone && grasp::params_within(*family_, p);
      break;
    }
    if (last_ok_ && grasp::tilt_angle_rad(p) <= family_->tilt_tolerance_rad &&
        (!run_found_ || last_.objective > run_best_.objective)) {
      run_found_ = true;
      run_best_ = last_;
      run_best_params_ = p;
    }
  }
  static double objective(unsigned, const double* x, double*, void* data) {
    auto& d = *static_cast<MultistartPeer*>(data);
    d.eval(x);
    return d.last_ok_ ? d.last_.objective : -1e3;
  }
  static void constraints(unsigned, double* result, unsigned, const double* x, double*,
                          void* data) {
    auto& d = *static_cast<MultistartPeer*>(data);
    d.eval(x);
    const double cone = std::cos(d.family_->tilt_tolerance_rad) - std::cos(x[2]) * std::cos(x[3]);
    result[0] = d.last_ok_ ? d.cfg_.constraints.min_clearance_m - d.last_clearance_ : 1.0;
    result[1] =
        d.last_ok_ ? d.cfg_.constraints.singular_floor - d.last_.margins.min_normalised : 1.0;
    result[2] = cone;
  }

  const robot::ArmModel* model_;
  grasp::ClearanceModel* clearance_;
  grasp::SelectorConfig cfg_;
  robot::Pose T_tcp_flange_;
  nlopt_opt opt_;
  const grasp::GraspFamily* family_ = nullptr;
  robot::Pose T_o_ = robot::Pose::Identity();
  int branch_ = 0;
  bool have_last_ = false;
  double last_x_[4] = {};
  grasp::ConfigScore last_{};
  double last_clearance_ = 0.0;
  bool last_ok_ = false;
  bool run_found_ = false;
  grasp::ConfigScore run_best_{};
  grasp::GraspParams run_best_params_{};
};

// The peer as it was first measured: every evaluation through the selector's public evaluate(),
// which redoes a selection's set-up each time (the object handed to the clearance, the request
// copied, the choice's poses composed). Kept to show what that set-up cost, side by side.
struct OldPeerData {
  grasp::GraspSelector* selector;
  const grasp::GraspRequest* request;
  const grasp::GraspFamily* family;
  const grasp::SelectorConfig* cfg;
  int branch;
  grasp::GraspChoice best;
  grasp::GraspChoice last;
  double last_x[4];
};

void old_peer_eval(OldPeerData& d, const double* x) {
  if (std::memcmp(d.last_x, x, sizeof(double) * 4) == 0 && d.last.evaluations >= 0) return;
  std::memcpy(d.last_x, x, sizeof(double) * 4);
  grasp::GraspParams p{x[0], x[1], x[2], x[3]};
  d.last = d.selector->evaluate(*d.request, 0, p, d.branch);
  d.last.evaluations = 0;
  if (d.last.ok() && grasp::tilt_angle_rad(p) <= d.family->tilt_tolerance_rad &&
      (!d.best.ok() || d.last.score.objective > d.best.score.objective)) {
    d.best = d.last;
  }
}

double old_peer_objective(unsigned, const double* x, double*, void* data) {
  auto& d = *static_cast<OldPeerData*>(data);
  old_peer_eval(d, x);
  return d.last.ok() ? d.last.score.objective : -1e3;
}

void old_peer_constraints(unsigned, double* result, unsigned, const double* x, double*,
                          void* data) {
  auto& d = *static_cast<OldPeerData*>(data);
  old_peer_eval(d, x);
  grasp::GraspParams p{x[0], x[1], x[2], x[3]};
  const double cone =
      std::cos(d.family->tilt_tolerance_rad) - std::cos(p.tilt_x_rad) * std::cos(p.tilt_y_rad);
  result[0] = d.last.ok() ? d.cfg->constraints.min_clearance_m - d.last.clearance_m : 1.0;
  result[1] =
      d.last.ok() ? d.cfg->constraints.singular_floor - d.last.score.margins.min_normalised : 1.0;
  result[2] = cone;
}

grasp::GraspChoice old_peer_select(grasp::GraspSelector& selector, const grasp::GraspRequest& req,
                                   const grasp::GraspFamily& f, const grasp::SelectorConfig& cfg,
                                   std::uint64_t seed) {
  robot::SplitMixRng rng(seed);
  grasp::GraspChoice best;
  nlopt_opt o = nlopt_create(NLOPT_LN_COBYLA, 4);
  const double t = f.tilt_tolerance_rad;
  const double tol[3] = {1e-6, 1e-6, 1e-9};
  OldPeerData d{&selector, &req, &f, &cfg, 0, {}, {}, {}};
  nlopt_set_max_objective(o, old_peer_objective, &d);
  nlopt_add_inequality_mconstraint(o, 3, old_peer_constraints, &d, tol);
  for (int b = 0; b < 8; ++b) {
    for (int k = 0; k < 3; ++k) {
      double x[4] = {rng.uniform(0.0, std::numbers::pi), 0.0, 0.0, 0.0};
      const double lb[4] = {x[0] - std::numbers::pi / 2, f.offset_min_m, -t, -t};
      const double ub[4] = {x[0] + std::numbers::pi / 2, f.offset_max_m, t, t};
      const double dx[4] = {0.3, 0.005, t / 3, t / 3};
      nlopt_set_lower_bounds(o, lb);
      nlopt_set_upper_bounds(o, ub);
      nlopt_set_initial_step(o, dx);
      nlopt_set_maxeval(o, 40);
      d.branch = b;
      d.best = grasp::GraspChoice{};
      d.last.evaluations = -1;
      nlopt_srand(seed);
      double fopt = 0.0;
      nlopt_optimize(o, x, &fopt);
      if (d.best.ok() && (!best.ok() || d.best.score.objective > best.score.objective))
        best = d.best;
    }
  }
  nlopt_destroy(o);
  return best;
}

// CPU per selection over every pose (ms), median of `rounds`.
double ms_per_selection(grasp::GraspSelector& selector, const grasp::GraspFamily& family,
                        const std::vector<robot::Pose>& T_objects, int rounds) {
  std::vector<double> t;
  for (int r = 0; r < rounds; ++r) {
    const double t0 = cpu_seconds();
    for (const robot::Pose& T_o : T_objects) {
      grasp::GraspRequest req;
      req.T_base_object = T_o;
      req.families = &family;
      req.family_count = 1;
      selector.select(req);
    }
    t.push_back((cpu_seconds() - t0) * 1e3 / static_cast<double>(T_objects.size()));
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

// CPU per clearance query (µs) over the recorded configurations, median of 5 rounds.
double us_per_query(grasp::ClearanceModel& c, const std::vector<robot::Joints>& qs,
                    const robot::Pose& T_o, double& checksum) {
  c.set_object(T_o);
  std::vector<double> t;
  for (int r = 0; r < 5; ++r) {
    const double t0 = cpu_seconds();
    for (const robot::Joints& q : qs) checksum += c.clearance_m(q);
    t.push_back((cpu_seconds() - t0) * 1e6 / static_cast<double>(qs.size()));
  }
  std::sort(t.begin(), t.end());
  return t[2];
}

}  // namespace

int main(int argc, char** argv) {
  int poses = 200;
  std::uint64_t seed = 1;
  grasp::SelectorConfig cfg;
  cfg.weights.distance = 0.0;  // no current configuration: rank by manipulability alone
  grasp::SceneClearanceConfig ccfg;
  bool quick = false;  // --quick 1: quality figures only (no timing rounds)
  // --grid-cache FILE: the grid optima, read when FILE exists (same --poses and --seed), else
  // computed and written (for trying selector variants quickly).
  std::string grid_cache;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (std::strcmp(argv[i], "--poses") == 0) poses = std::atoi(argv[i + 1]);
    if (std::strcmp(argv[i], "--seed") == 0) seed = std::strtoull(argv[i + 1], nullptr, 10);
    if (std::strcmp(argv[i], "--starts") == 0) cfg.starts = std::atoi(argv[i + 1]);
    if (std::strcmp(argv[i], "--local-evals") == 0) cfg.local_evaluations = std::atoi(argv[i + 1]);
    if (std::strcmp(argv[i], "--reach") == 0) ccfg.reach_m = std::atof(argv[i + 1]);
    if (std::strcmp(argv[i], "--start-tolerance") == 0)
      cfg.start_clearance_tolerance_m = std::atof(argv[i + 1]);
    if (std::strcmp(argv[i], "--kept") == 0) cfg.kept_per_branch = std::atoi(argv[i + 1]);
    if (std::strcmp(argv[i], "--quick") == 0) quick = std::atoi(argv[i + 1]) != 0;
    if (std::strcmp(argv[i], "--grid-cache") == 0) grid_cache = argv[i + 1];
    if (std::strcmp(argv[i], "--yaw-step") == 0)
      cfg.prescreen_yaw_step_rad = std::atof(argv[i + 1]);
    if (std::strcmp(argv[i], "--algorithm") == 0) {
      if (std::strcmp(argv[i + 1], "bobyqa") == 0) cfg.algorithm = grasp::LocalAlgorithm::kBobyqa;
      if (std::strcmp(argv[i + 1], "sbplx") == 0) cfg.algorithm = grasp::LocalAlgorithm::kSbplx;
    }
  }
  const robot::ArmModel model = robot::ur5e_model();
  const robot::ArmFrames frames;
  const col::Scene scene = col::default_lab_scene();
  const col::ArmCapsuleModel arm = col::ArmCapsuleModel::for_arm(model);
  const col::RobotLinkFrames link_frames(model);
  grasp::SceneClearance clearance(scene, arm, link_frames, ccfg);
  grasp::SceneClearanceConfig unbounded_cfg = ccfg;
  unbounded_cfg.reach_m = std::numeric_limits<double>::infinity();
  grasp::SceneClearance unbounded(scene, arm, link_frames, unbounded_cfg);
  CheckerClearance checker(scene, "table_top", arm, link_frames, ccfg.self_credit_m);
  col::Scene boxes = scene;  // the same without the flask: FCL's share of the checker's time
  std::erase_if(boxes.objects,
                [](const col::SceneObject& o) { return o.kind != col::SceneObject::Kind::kBox; });
  CheckerClearance checker_boxes(boxes, "table_top", arm, link_frames, ccfg.self_credit_m);
  RecordingClearance recording(clearance);
  const grasp::GraspFamily family = grasp::define_grasp(0.01, 0.05, 0.10);
  grasp::GraspSelector selector(model, frames, &recording, cfg);

  robot::SplitMixRng rng(seed);
  std::vector<robot::Pose> T_objects;
  for (int i = 0; i < poses; ++i) T_objects.push_back(object_pose(rng, scene));

  // The reference optimum comes from outside the model under test: a grid twice as dense in yaw
  // (every 0.5°), with 5 offset levels and a 13 × 13 tilt lattice, screened with the checker pair
  // (CheckerClearance), not SceneClearance. The old grid (1°, 3 levels, 11 × 11, screened with
  // SceneClearance, the selector's own clearance) is kept beside it for the before/after figure.
  const GridDensity reference_density{360, 5, 13};
  const GridDensity old_density{180, 3, 11};
  std::vector<double> grid_best(static_cast<std::size_t>(poses), -1.0);
  std::vector<double> old_grid_best(static_cast<std::size_t>(poses), -1.0);
  if (!grid_cache.empty()) {
    if (FILE* f = std::fopen(grid_cache.c_str(), "r")) {
      for (std::size_t i = 0; i < grid_best.size(); ++i) {
        if (std::fscanf(f, "%lf %lf", &grid_best[i], &old_grid_best[i]) != 2) {
          grid_best[i] = old_grid_best[i] = -1.0;
        }
      }
      std::fclose(f);
    }
  }
  int within2 = 0, within5 = 0, fixed2 = 0, fixed5 = 0, peer2 = 0, grid_infeasible = 0;
  int within2_old = 0, reference_above_old = 0;
  MultistartPeer peer(model, frames, &clearance, cfg);
  int violations = 0, support_not_table = 0;
  long evaluations = 0;
  long queries = 0;
  double worst_ratio = 1e9;
  clearance.reset_stats();
  for (int i = 0; i < poses; ++i) {
    const robot::Pose& T_o = T_objects[static_cast<std::size_t>(i)];
    grasp::GraspRequest req;
    req.T_base_object = T_o;
    req.families = &family;
    req.family_count = 1;
    const long q0 = recording.queries;
    const grasp::GraspChoice c = selector.select(req);
    queries += recording.queries - q0;
    evaluations += c.evaluations;
    if (clearance.support_object() < 0 ||
        clearance.object_name(clearance.support_object()) != "table_top") {
      ++support_not_table;
    }
    GridResult g;
    GridResult g_old;
    if (grid_best[static_cast<std::size_t>(i)] >= 0.0) {
      g.best_manipulability = grid_best[static_cast<std::size_t>(i)];
      g_old.best_manipulability = old_grid_best[static_cast<std::size_t>(i)];
    } else {
      g = grid_search(model, frames, checker, family, cfg, T_o, reference_density, &checker_boxes);
      g_old = grid_search(model, frames, clearance, family, cfg, T_o, old_density);
      grid_best[static_cast<std::size_t>(i)] = g.best_manipulability;
      old_grid_best[static_cast<std::size_t>(i)] = g_old.best_manipulability;
    }
    reference_above_old += g.best_manipulability > g_old.best_manipulability * (1 + 1e-9) ? 1 : 0;
    const grasp::GraspChoice pc = peer.select(selector, req, seed);
    const bool peer_met = constraints_met(model, frames, checker, family, cfg, T_o, pc);
    const grasp::GraspChoice fixed = selector.evaluate(req, 0, grasp::GraspParams{});
    const bool met = constraints_met(model, frames, checker, family, cfg, T_o, c);
    if (c.ok() && !met) ++violations;
    if (g.best_manipulability <= 0.0) {
      ++grid_infeasible;
      // Nothing feasible on the grid: a correct selector reports infeasible too (or finds one
      // the grid missed, which is still right as long as it meets the constraints).
      if (!c.ok() || met) {
        ++within2;
        ++within5;
      }
      if (g_old.best_manipulability <= 0.0
              ? (!c.ok() || met)
              : (met && c.score.manipulability >= 0.98 * g_old.best_manipulability)) {
        ++within2_old;
      }
      if (!fixed.ok()) {
        ++fixed2;
        ++fixed5;
      }
      if (!pc.ok() || peer_met) ++peer2;
      continue;
    }
    const double ratio = met ? c.score.manipulability / g.best_manipulability : 0.0;
    if (g_old.best_manipulability <= 0.0
            ? (!c.ok() || met)
            : (met && c.score.manipulability >= 0.98 * g_old.best_manipulability)) {
      ++within2_old;
    }
    worst_ratio = std::min(worst_ratio, ratio);
    within2 += ratio >= 0.98 ? 1 : 0;
    within5 += ratio >= 0.95 ? 1 : 0;
    const double fixed_ratio =
        fixed.ok() ? fixed.score.manipulability / g.best_manipulability : 0.0;
    fixed2 += fixed_ratio >= 0.98 ? 1 : 0;
    fixed5 += fixed_ratio >= 0.95 ? 1 : 0;
    const double peer_ratio = peer_met ? pc.score.manipulability / g.best_manipulability : 0.0;
    peer2 += peer_ratio >= 0.98 ? 1 : 0;
    if (ratio < 0.98) {
      std::fprintf(stderr, "pose %d: ratio %.4f (status %s, branch %d)\n", i, ratio,
                   grasp::to_string(c.status), c.branch);
    }
  }

  if (!grid_cache.empty()) {
    if (FILE* f = std::fopen(grid_cache.c_str(), "w")) {
      for (std::size_t k = 0; k < grid_best.size(); ++k) {
        std::fprintf(f, "%.17g %.17g\n", grid_best[k], old_grid_best[k]);
      }
      std::fclose(f);
    }
  }
  if (quick) {
    std::printf("RESULT grasp_within_2pct %.4f fraction\n", static_cast<double>(within2) / poses);
    std::printf("RESULT grasp_within_2pct_of_old_grid %.4f fraction\n",
                static_cast<double>(within2_old) / poses);
    std::printf("RESULT grasp_reference_above_old_grid_poses %d poses\n", reference_above_old);
    std::printf("RESULT grasp_evaluations_mean %.1f evaluations\n",
                static_cast<double>(evaluations) / poses);
    std::printf("RESULT grasp_clearance_queries_mean %.1f queries\n",
                static_cast<double>(queries) / poses);
    return 0;
  }
  // Clearance cost per query, on the configurations the selections asked about (all objects on
  // the table top: one support for every recorded query).
  double checksum = 0.0;
  const std::vector<robot::Joints> qs = recording.kept;
  const double us_checker = us_per_query(checker, qs, T_objects[0], checksum);
  const double us_checker_boxes = us_per_query(checker_boxes, qs, T_objects[0], checksum);
  const double us_unbounded = us_per_query(unbounded, qs, T_objects[0], checksum);
  clearance.reset_stats();
  const double us_ours = us_per_query(clearance, qs, T_objects[0], checksum);
  const grasp::SceneClearanceStats st = clearance.stats();
  const double per_q = static_cast<double>(st.queries);

  // CPU per selection: ours (5 rounds), the peer (3), the checker pair as the clearance (3), and
  // no clearance at all (3).
  grasp::GraspSelector plain(model, frames, &clearance, cfg);
  const double ms = ms_per_selection(plain, family, T_objects, 5);
  // The peer with the selector's set-up, and as first measured (evaluate() per evaluation),
  // alternating by round so that neither always runs first.
  MultistartPeer timed_peer(model, frames, &clearance, cfg);
  std::vector<double> peer_rounds;
  std::vector<double> old_peer_rounds;
  for (int r = 0; r < 6; ++r) {
    const bool old = (r % 2) == 1;
    const double t0 = cpu_seconds();
    for (const robot::Pose& T_o : T_objects) {
      grasp::GraspRequest req;
      req.T_base_object = T_o;
      req.families = &family;
      req.family_count = 1;
      if (old) {
        old_peer_select(plain, req, family, cfg, seed);
      } else {
        timed_peer.select(plain, req, seed);
      }
    }
    (old ? old_peer_rounds : peer_rounds).push_back((cpu_seconds() - t0) * 1e3 / poses);
  }
  std::sort(peer_rounds.begin(), peer_rounds.end());
  std::sort(old_peer_rounds.begin(), old_peer_rounds.end());
  grasp::GraspSelector with_checker(model, frames, &checker, cfg);
  const double ms_checker = ms_per_selection(with_checker, family, T_objects, 3);
  grasp::GraspSelector no_scene(model, frames, nullptr, cfg);
  const double ms_no_scene = ms_per_selection(no_scene, family, T_objects, 3);

  std::fprintf(stderr,
               "grid infeasible poses %d, constraint violations %d, worst ratio %.4f, support not "
               "the table %d, checksum %.3f\n",
               grid_infeasible, violations, worst_ratio, support_not_table, checksum);
  std::fprintf(stderr,
               "per bounded query: %.2f exact capsule-object distances (%.3f FCL mesh), %.2f "
               "capsule pairs, over %zu recorded configurations\n",
               static_cast<double>(st.object_tests) / per_q,
               static_cast<double>(st.mesh_tests) / per_q,
               static_cast<double>(st.self_tests) / per_q, qs.size());
  std::printf("RESULT grasp_within_2pct %.4f fraction\n", static_cast<double>(within2) / poses);
  std::printf("RESULT grasp_within_5pct %.4f fraction\n", static_cast<double>(within5) / poses);
  std::printf("RESULT grasp_fixed_within_2pct %.4f fraction\n",
              static_cast<double>(fixed2) / poses);
  std::printf("RESULT grasp_fixed_within_5pct %.4f fraction\n",
              static_cast<double>(fixed5) / poses);
  std::printf("RESULT grasp_grid_infeasible_poses %d poses\n", grid_infeasible);
  std::printf("RESULT grasp_evaluations_mean %.1f evaluations\n",
              static_cast<double>(evaluations) / poses);
  std::printf("RESULT grasp_clearance_queries_mean %.1f queries\n",
              static_cast<double>(queries) / poses);
  std::printf("RESULT grasp_clearance_us_checker %.3f us\n", us_checker);
  std::printf("RESULT grasp_clearance_us_checker_without_mesh %.3f us\n", us_checker_boxes);
  std::printf("RESULT grasp_clearance_us_unbounded %.3f us\n", us_unbounded);
  std::printf("RESULT grasp_clearance_us %.3f us\n", us_ours);
  std::printf("RESULT grasp_clearance_vs_checker_time_ratio %.4f x\n", us_ours / us_checker);
  std::printf("RESULT grasp_ms_per_selection_checker %.4f ms\n", ms_checker);
  std::printf("RESULT grasp_ms_per_selection_no_scene %.4f ms\n", ms_no_scene);
  std::printf("RESULT grasp_multistart_peer_within_2pct %.4f fraction\n",
              static_cast<double>(peer2) / poses);
  std::printf("RESULT grasp_multistart_peer_ms_per_selection %.4f ms\n", peer_rounds[1]);
  std::printf("RESULT grasp_vs_multistart_time_ratio %.3f x\n", ms / peer_rounds[1]);
  std::printf("RESULT grasp_multistart_peer_evaluate_setup_ms_per_selection %.4f ms\n",
              old_peer_rounds[1]);
  std::printf("RESULT grasp_vs_multistart_evaluate_setup_time_ratio %.3f x\n",
              ms / old_peer_rounds[1]);
  std::printf("RESULT grasp_within_2pct_of_old_grid %.4f fraction\n",
              static_cast<double>(within2_old) / poses);
  std::printf("RESULT grasp_reference_above_old_grid_poses %d poses\n", reference_above_old);
  std::printf("RESULT grasp_ms_per_selection %.4f ms\n", ms);
  return 0;
}
