#include "labmm/planners/grasp/grasp_selector.hpp"

#include <nlopt.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "labmm/core/robot/inverse_kinematics.hpp"

namespace labmm::planners::grasp {
namespace robot = core::robot;

namespace {
constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kPenalty = -1e3;  // objective of a point the branch cannot reach
constexpr int kMaxDims = 4;
constexpr int kConstraintCount = 3;        // clearance, singularity floor, tilt cone
constexpr int kMaxLocalEvaluations = 256;  // per start (SelectorConfig::local_evaluations)

struct Candidate {
  double objective = -std::numeric_limits<double>::infinity();
  GraspParams params{};
  Joints q = Joints::Zero();
  int family = -1;
  int branch = -1;
};

struct Best {
  bool valid = false;
  GraspParams params{};
  ConfigScore score{};
  double clearance_m = 0.0;
};

struct Start {
  Candidate origin{};
  GraspParams base{};  // where the run begins (fixed, so that a resumed run replays exactly)
  bool started = false;
  int evals_left = 0;  // fresh evaluations this start may still spend
  bool done = false;
  Best best{};
};

double cone_constraint(const GraspFamily& f, const GraspParams& p) {
  // ≤ 0 inside the cone; in cos units, smooth through the apex (unlike the angle itself).
  return std::cos(f.tilt_tolerance_rad) - std::cos(p.tilt_x_rad) * std::cos(p.tilt_y_rad);
}

nlopt_algorithm to_nlopt(LocalAlgorithm a) {
  switch (a) {
    case LocalAlgorithm::kBobyqa:
      return NLOPT_LN_BOBYQA;
    case LocalAlgorithm::kSbplx:
      return NLOPT_LN_SBPLX;
    case LocalAlgorithm::kCobyla:
      break;
  }
  return NLOPT_LN_COBYLA;
}
}  // namespace

struct GraspSelector::Impl {
  enum class Phase : std::uint8_t { kIdle, kPrescreen, kPick, kLocal, kFinish, kDone };

  GraspSelector* self = nullptr;
  std::array<nlopt_opt, kMaxDims> opts{};  // by number of free variables
  LocalAlgorithm opts_algorithm = LocalAlgorithm::kCobyla;

  GraspRequest req{};
  Joints q_current = Joints::Zero();
  bool has_current = false;
  Pose T_tcp_flange = Pose::Identity();
  Phase phase = Phase::kIdle;
  int evaluations = 0;
  int slice_left = 0;
  int slice_used = 0;
  Infeasible furthest = Infeasible::kNone;  // the furthest check any evaluation failed at

  // Prescreen lattice.
  int family_index = 0;
  int point_index = 0;
  std::array<std::array<std::array<Candidate, kMaxKept>, kBranches>, kMaxFamilies> kept{};
  std::array<std::array<int, kBranches>, kMaxFamilies> kept_count{};

  // Starts.
  std::array<Candidate, kMaxFamilies * kBranches * kMaxKept> merged{};
  int merged_count = 0;
  int pick_index = 0;
  bool warm_done = false;
  std::array<Start, kMaxStarts> starts{};
  int start_count = 0;
  std::array<Candidate, kMaxStarts> backups{};  // collide, largest clearance first
  std::array<double, kMaxStarts> backup_clearance{};
  int backup_count = 0;
  // A candidate whose symmetry copies are being tried (one per pick step).
  bool pending = false;
  Candidate pending_origin{};
  Candidate pending_c{};  // the clearest copy so far
  double pending_clearance = 0.0;
  int pending_copy = 1;
  int local_index = 0;
  // When every start ended infeasible: one more round from the next distinct basins of the
  // prescreen, whatever their clearance (the signed clearance leads COBYLA out of a collision).
  bool rescued = false;
  std::array<Candidate, kMaxStarts> tried{};
  int tried_count = 0;

  // The local run in progress.
  Start* run = nullptr;
  const GraspFamily* run_family = nullptr;
  std::array<int, kMaxDims> dims{};  // parameter index (0 yaw, 1 offset, 2 tilt x, 3 tilt y)
  int dim_count = 0;
  GraspParams run_base{};
  // A run cut by the end of a slice is re-run from the same start in the next slice: NLopt is
  // deterministic, so it asks for the same points again and this memo answers them for free.
  struct MemoEntry {
    std::array<double, kMaxDims> x{};
    double f = 0.0;
    std::array<double, kConstraintCount> c{};
  };
  std::array<MemoEntry, kMaxLocalEvaluations> memo{};
  int memo_count = 0;
  int memo_index = 0;
  nlopt_opt run_opt = nullptr;
  std::array<double, kMaxDims> last_x{};
  bool last_valid = false;
  double last_f = 0.0;
  std::array<double, kConstraintCount> last_c{};

  // Finish.
  int finish_copy = 1;
  Best chosen{};
  int chosen_family = -1;
  int chosen_branch = -1;
  bool kept_previous = false;

  ~Impl() {
    for (nlopt_opt o : opts) {
      if (o != nullptr) nlopt_destroy(o);
    }
  }

  const SelectorConfig& cfg() const { return self->config_; }
  const robot::ArmModel& model() const { return *self->model_; }
  const Joints* current() const { return has_current ? &q_current : nullptr; }

  void build_opts() {
    for (nlopt_opt& o : opts) {
      if (o != nullptr) nlopt_destroy(o);
      o = nullptr;
    }
    opts_algorithm = cfg().algorithm;
    for (int n = 1; n <= kMaxDims; ++n) {
      nlopt_opt o = nlopt_create(to_nlopt(opts_algorithm), static_cast<unsigned>(n));
      nlopt_set_max_objective(o, &Impl::objective_cb, this);
      if (opts_algorithm == LocalAlgorithm::kCobyla) {
        const std::array<double, kConstraintCount> tol{1e-6, 1e-6, 1e-9};
        nlopt_add_inequality_mconstraint(o, kConstraintCount, &Impl::constraint_cb, this,
                                         tol.data());
      }
      opts[static_cast<std::size_t>(n - 1)] = o;
    }
  }

  void note_failure(Infeasible f) {
    if (static_cast<int>(f) > static_cast<int>(furthest)) furthest = f;
  }

  bool spend() {
    if (slice_left <= 0) return false;
    --slice_left;
    ++slice_used;
    ++evaluations;
    return true;
  }

  // IK for one family member; fills up to 8 scored configurations.
  robot::IkSolutions solve(const GraspFamily& f, const GraspParams& p) const {
    const Pose T_tcp = grasp_pose(f, req.T_base_object, p);
    return robot::solve_ik(model(), T_tcp * T_tcp_flange, has_current ? q_current[5] : 0.0);
  }

  // Scores one IK solution, clearance included (the clearance only when the cheap checks pass).
  void score_solution(const Joints& q, ConfigScore& out, double& clearance) {
    out = score_configuration(model(), q, current(), cfg().weights, cfg().constraints);
    clearance = std::numeric_limits<double>::infinity();
    if (out.failed == Infeasible::kNone && self->clearance_ != nullptr) {
      clearance = self->clearance_->clearance_m(out.q_rad);
      if (clearance < cfg().constraints.min_clearance_m) out.failed = Infeasible::kCollision;
    }
    note_failure(out.failed);
  }

  // Scores the given branch at p; false when the branch does not reach.
  bool score_branch(const GraspFamily& f, const GraspParams& p, int branch, ConfigScore& out,
                    double& clearance) {
    const robot::IkSolutions sol = solve(f, p);
    for (int k = 0; k < sol.count; ++k) {
      const Joints& q = sol.q[static_cast<std::size_t>(k)];
      if (branch_of(model(), q) != branch) continue;
      score_solution(q, out, clearance);
      return true;
    }
    note_failure(Infeasible::kUnreachable);
    return false;
  }

  // ---- prescreen ------------------------------------------------------------------------

  int yaw_count(const GraspFamily& f) const {
    const double step = std::max(cfg().prescreen_yaw_step_rad, 1e-3);
    if (f.yaw_continuous()) {
      const double width = f.axial() ? kTwoPi / f.copies() : kTwoPi;
      return std::max(1, static_cast<int>(std::ceil(width / step - 1e-9)));
    }
    const int per_copy = 2 * static_cast<int>(std::ceil(f.yaw_half_range_rad / step - 1e-9)) + 1;
    return f.axial() ? per_copy : per_copy * f.copies();
  }
  static int tilt_count(const GraspFamily& f) { return f.tilt_tolerance_rad > 0.0 ? 5 : 1; }
  static double canonical_offset(const GraspFamily& f) {
    return std::clamp(0.0, f.offset_min_m, f.offset_max_m);
  }

  GraspParams lattice_point(const GraspFamily& f, int index) const {
    const int nt = tilt_count(f);
    const int iy = index / nt;
    const int it = index % nt;
    GraspParams p;
    if (f.yaw_continuous()) {
      const double width = f.axial() ? kTwoPi / f.copies() : kTwoPi;
      p.yaw_rad = width * iy / yaw_count(f);
    } else {
      const double step = std::max(cfg().prescreen_yaw_step_rad, 1e-3);
      const int half = static_cast<int>(std::ceil(f.yaw_half_range_rad / step - 1e-9));
      const int per_copy = 2 * half + 1;
      const int copy = iy / per_copy;
      const int j = iy % per_copy - half;
      const double spacing = half > 0 ? f.yaw_half_range_rad / half : 0.0;
      p.yaw_rad = copy * (kTwoPi / f.copies()) + j * spacing;
    }
    p.offset_m = canonical_offset(f);
    const double t = cfg().prescreen_tilt_fraction * f.tilt_tolerance_rad;
    static constexpr std::array<std::array<double, 2>, 5> kRing{
        {{0.0, 0.0}, {1.0, 0.0}, {-1.0, 0.0}, {0.0, 1.0}, {0.0, -1.0}}};
    p.tilt_x_rad = kRing[static_cast<std::size_t>(it)][0] * t;
    p.tilt_y_rad = kRing[static_cast<std::size_t>(it)][1] * t;
    return p;
  }

  void keep(const Candidate& c) {
    auto& list = kept[static_cast<std::size_t>(c.family)][static_cast<std::size_t>(c.branch)];
    int& n = kept_count[static_cast<std::size_t>(c.family)][static_cast<std::size_t>(c.branch)];
    const int cap = std::clamp(cfg().kept_per_branch, 1, kMaxKept);
    if (n == cap && c.objective <= list[static_cast<std::size_t>(n - 1)].objective) return;
    int i = n < cap ? n++ : n - 1;
    while (i > 0 && list[static_cast<std::size_t>(i - 1)].objective < c.objective) {
      list[static_cast<std::size_t>(i)] = list[static_cast<std::size_t>(i - 1)];
      --i;
    }
    list[static_cast<std::size_t>(i)] = c;
  }

  void prescreen_one() {
    const GraspFamily& f = req.families[family_index];
    const GraspParams p = lattice_point(f, point_index);
    const robot::IkSolutions sol = solve(f, p);
    if (sol.count == 0) note_failure(Infeasible::kUnreachable);
    for (int k = 0; k < sol.count; ++k) {
      const ConfigScore s = score_configuration(model(), sol.q[static_cast<std::size_t>(k)],
                                                current(), cfg().weights, cfg().constraints);
      note_failure(s.failed);
      if (s.failed != Infeasible::kNone) continue;
      keep({s.objective, p, s.q_rad, family_index, s.branch});
    }
    if (++point_index >= yaw_count(f) * tilt_count(f)) {
      point_index = 0;
      ++family_index;
    }
  }

  // ---- starts ---------------------------------------------------------------------------

  void merge_kept() {
    merged_count = 0;
    for (int f = 0; f < req.family_count; ++f) {
      for (int b = 0; b < kBranches; ++b) {
        for (int i = 0; i < kept_count[static_cast<std::size_t>(f)][static_cast<std::size_t>(b)];
             ++i) {
          merged[static_cast<std::size_t>(merged_count++)] =
              kept[static_cast<std::size_t>(f)][static_cast<std::size_t>(b)]
                  [static_cast<std::size_t>(i)];
        }
      }
    }
    std::sort(merged.begin(), merged.begin() + merged_count,
              [](const Candidate& a, const Candidate& b) { return a.objective > b.objective; });
  }

  bool same_basin(const Candidate& a, const Candidate& b) const {
    if (a.family != b.family || a.branch != b.branch) return false;
    const GraspFamily& f = req.families[a.family];
    double dyaw = a.params.yaw_rad - b.params.yaw_rad;
    dyaw = f.axial() ? yaw_from_copy_rad(f, dyaw) : std::remainder(dyaw, kTwoPi);
    return std::abs(dyaw) < 2.5 * cfg().prescreen_yaw_step_rad;
  }

  int wanted_starts() const { return std::clamp(cfg().starts, 1, kMaxStarts); }

  void add_start(const Candidate& c, const Best* best) {
    Start& s = starts[static_cast<std::size_t>(start_count++)];
    s = Start{};
    s.origin = c;
    s.evals_left = std::clamp(cfg().local_evaluations, 0, kMaxLocalEvaluations);
    if (best != nullptr) s.best = *best;
  }

  // One clearance check of a prescreen candidate (or of the previous choice's warm start).
  void pick_one() {
    if (!warm_done) {
      warm_done = true;
      if (req.follow && self->has_previous_ && self->previous_.family < req.family_count) {
        const GraspChoice& prev = self->previous_;
        Candidate c{kPenalty, prev.params, prev.score.q_rad, prev.family, prev.branch};
        Best b;
        ConfigScore s;
        double clearance = 0.0;
        spend();
        if (score_branch(req.families[prev.family], prev.params, prev.branch, s, clearance) &&
            s.failed == Infeasible::kNone) {
          b = {true, prev.params, s, clearance};
          c.objective = s.objective;
        }
        add_start(c, b.valid ? &b : nullptr);  // even when infeasible: COBYLA may recover it
        return;
      }
    }
    if (pending) {
      // A symmetry copy of the pending candidate: the same grasp with θ6 turned, the wrist
      // camera on the other side. One evaluation per call.
      const GraspFamily& f = req.families[pending_c.family];
      GraspParams p = pending_origin.params;
      p.yaw_rad += pending_copy * (kTwoPi / f.copies());
      ++pending_copy;
      spend();
      ConfigScore s;
      double clearance = 0.0;
      if (score_branch(f, p, pending_origin.branch, s, clearance) &&
          s.failed != Infeasible::kUnreachable && clearance > pending_clearance) {
        pending_c = {s.objective, p, s.q_rad, pending_origin.family, pending_origin.branch};
        pending_clearance = clearance;
      }
      if (pending_copy < f.copies() && !start_clear(pending_clearance)) return;
      pending = false;
      accept(pending_c, pending_clearance);
      return;
    }
    if (pick_index >= merged_count) return;
    const Candidate& c = merged[static_cast<std::size_t>(pick_index++)];
    for (int i = 0; i < start_count; ++i) {
      if (same_basin(starts[static_cast<std::size_t>(i)].origin, c)) return;
    }
    double clearance = std::numeric_limits<double>::infinity();
    if (self->clearance_ != nullptr) {
      spend();
      clearance = self->clearance_->clearance_m(c.q);
    }
    // An axial family's copies reach the same grasp with θ6 turned by the period: the arm is
    // the same but a non-symmetric tool (the wrist camera) is not, so a candidate that is not
    // clear is tried in its other copies before it is given up.
    const GraspFamily& f = req.families[c.family];
    if (!start_clear(clearance) && f.axial() && f.copies() > 1) {
      pending = true;
      pending_origin = c;
      pending_c = c;
      pending_clearance = clearance;
      pending_copy = 1;
      return;
    }
    accept(c, clearance);
  }

  // A start may be slightly in collision: the clearance is signed, so COBYLA climbs out, and
  // the best basin is often one whose lattice point grazes an instrument.
  bool start_clear(double clearance) const {
    return clearance >= cfg().constraints.min_clearance_m - cfg().start_clearance_tolerance_m;
  }

  // Starts from c when it is clear enough, else keeps it among the backups.
  void accept(const Candidate& c, double clearance) {
    if (start_clear(clearance)) {
      ConfigScore s =
          score_configuration(model(), c.q, current(), cfg().weights, cfg().constraints);
      const Best b{clearance >= cfg().constraints.min_clearance_m, c.params, s, clearance};
      add_start(c, b.valid ? &b : nullptr);
      return;
    }
    note_failure(Infeasible::kCollision);
    // Keep the least-colliding few: if nothing is clear, COBYLA starts from them.
    int i = std::min(backup_count, kMaxStarts - 1);
    if (backup_count < kMaxStarts) ++backup_count;
    if (i == kMaxStarts - 1 && clearance <= backup_clearance[static_cast<std::size_t>(i)]) return;
    while (i > 0 && backup_clearance[static_cast<std::size_t>(i - 1)] < clearance) {
      backups[static_cast<std::size_t>(i)] = backups[static_cast<std::size_t>(i - 1)];
      backup_clearance[static_cast<std::size_t>(i)] =
          backup_clearance[static_cast<std::size_t>(i - 1)];
      --i;
    }
    backups[static_cast<std::size_t>(i)] = c;
    backup_clearance[static_cast<std::size_t>(i)] = clearance;
  }

  bool pick_finished() const {
    return warm_done && !pending && (start_count >= wanted_starts() || pick_index >= merged_count);
  }

  void end_pick() {
    if (start_count == 0) {
      for (int i = 0; i < backup_count && start_count < wanted_starts(); ++i) {
        add_start(backups[static_cast<std::size_t>(i)], nullptr);
      }
    }
    local_index = 0;
    phase = Phase::kLocal;
  }

  // Starts the rescue round; false when there is nothing left to try.
  bool begin_rescue() {
    rescued = true;
    tried_count = 0;
    for (int i = 0; i < start_count; ++i) {
      tried[static_cast<std::size_t>(tried_count++)] = starts[static_cast<std::size_t>(i)].origin;
    }
    start_count = 0;
    for (; pick_index < merged_count && start_count < wanted_starts(); ++pick_index) {
      const Candidate& c = merged[static_cast<std::size_t>(pick_index)];
      bool fresh = true;
      for (int i = 0; fresh && i < tried_count; ++i) {
        fresh = !same_basin(tried[static_cast<std::size_t>(i)], c);
      }
      for (int i = 0; fresh && i < start_count; ++i) {
        fresh = !same_basin(starts[static_cast<std::size_t>(i)].origin, c);
      }
      if (fresh) add_start(c, nullptr);
    }
    local_index = 0;
    return start_count > 0;
  }

  // ---- local runs -----------------------------------------------------------------------

  static double& param_ref(GraspParams& p, int d) {
    switch (d) {
      case 0:
        return p.yaw_rad;
      case 1:
        return p.offset_m;
      case 2:
        return p.tilt_x_rad;
      default:
        return p.tilt_y_rad;
    }
  }

  GraspParams params_of(const double* x) const {
    GraspParams p = run_base;
    for (int i = 0; i < dim_count; ++i) param_ref(p, dims[static_cast<std::size_t>(i)]) = x[i];
    return p;
  }

  void evaluate_x(const double* x) {
    bool same = last_valid;
    for (int i = 0; same && i < dim_count; ++i) same = last_x[static_cast<std::size_t>(i)] == x[i];
    if (same) return;
    for (int i = 0; i < dim_count; ++i) last_x[static_cast<std::size_t>(i)] = x[i];
    last_valid = true;
    if (memo_index < memo_count) {
      const MemoEntry& e = memo[static_cast<std::size_t>(memo_index)];
      bool replay = true;
      for (int i = 0; replay && i < dim_count; ++i)
        replay = e.x[static_cast<std::size_t>(i)] == x[i];
      if (replay) {
        ++memo_index;
        last_f = e.f;
        last_c = e.c;
        return;
      }
      memo_count = memo_index;  // diverged (should not happen): evaluate from here on
    }
    const GraspParams p = params_of(x);
    const double cone = cone_constraint(*run_family, p);
    if (run->evals_left <= 0 || !spend()) {
      // Out of this slice (or of the start's budget): stop; the next slice replays up to here.
      nlopt_force_stop(run_opt);
      last_f = kPenalty;
      last_c = {1.0, 1.0, cone};
      return;
    }
    --run->evals_left;
    evaluate_fresh(x, p, cone);
    if (memo_count < kMaxLocalEvaluations) {
      MemoEntry& e = memo[static_cast<std::size_t>(memo_count++)];
      for (int i = 0; i < dim_count; ++i) e.x[static_cast<std::size_t>(i)] = x[i];
      e.f = last_f;
      e.c = last_c;
      memo_index = memo_count;
    }
  }

  void evaluate_fresh(const double* /*x*/, const GraspParams& p, double cone) {
    ConfigScore s;
    double clearance = 0.0;
    if (!score_branch(*run_family, p, run->origin.branch, s, clearance)) {
      last_f = kPenalty;
      last_c = {1.0, 1.0, cone};
      return;
    }
    const Constraints& c = cfg().constraints;
    last_f = s.objective;
    // No clearance when a cheaper check failed first: report it as met, the failed one isn't.
    const double clear_c = std::isfinite(clearance) ? c.min_clearance_m - clearance : -1.0;
    last_c = {clear_c, c.singular_floor - s.margins.min_normalised, cone};
    if (s.joint_limit_margin_rad < 0.0) last_c[1] = 1.0;
    const bool feasible =
        s.failed == Infeasible::kNone && cone <= 0.0 && params_within(*run_family, p, 1e-9);
    if (feasible && (!run->best.valid || s.objective > run->best.score.objective)) {
      run->best = {true, p, s, clearance};
    }
  }

  static double objective_cb(unsigned /*n*/, const double* x, double* /*grad*/, void* data) {
    auto* self = static_cast<Impl*>(data);
    self->evaluate_x(x);
    if (self->opts_algorithm == LocalAlgorithm::kCobyla) return self->last_f;
    // Penalised objective for the bound-only algorithms (clearance scaled to ~cm).
    double violation = 100.0 * std::max(0.0, self->last_c[0]);
    violation += std::max(0.0, self->last_c[1]) + 10.0 * std::max(0.0, self->last_c[2]);
    return self->last_f - 1e3 * violation;
  }

  static void constraint_cb(unsigned m, double* result, unsigned /*n*/, const double* x,
                            double* /*grad*/, void* data) {
    auto* self = static_cast<Impl*>(data);
    self->evaluate_x(x);
    for (unsigned i = 0; i < m; ++i) result[i] = self->last_c[i];
  }

  // Runs start s until it converges, spends its evaluations or the slice ends (then the next
  // slice re-runs it, the memo replaying what was already evaluated).
  void local_run(Start& s) {
    run = &s;
    run_family = &req.families[s.origin.family];
    const GraspFamily& f = *run_family;
    if (!s.started) {
      s.started = true;
      s.base = s.best.valid ? s.best.params : s.origin.params;
      memo_count = 0;
    }
    memo_index = 0;
    run_base = s.base;
    dim_count = 0;
    std::array<double, kMaxDims> lb{};
    std::array<double, kMaxDims> ub{};
    std::array<double, kMaxDims> dx{};
    std::array<double, kMaxDims> xtol{};
    std::array<double, kMaxDims> x{};
    const double yaw_step = std::max(cfg().prescreen_yaw_step_rad, 1e-3);
    auto add = [&](int d, double lo, double hi, double step, double tol) {
      const auto i = static_cast<std::size_t>(dim_count++);
      dims[i] = d;
      lb[i] = lo;
      ub[i] = hi;
      x[i] = std::clamp(param_ref(run_base, d), lo, hi);
      dx[i] = std::min(step, 0.5 * (hi - lo));
      xtol[i] = tol;
    };
    const double y0 = run_base.yaw_rad;
    if (f.yaw_continuous()) {
      add(0, y0 - 2.0 * yaw_step, y0 + 2.0 * yaw_step, 0.5 * yaw_step, 1e-4);
    } else if (f.yaw_half_range_rad > 0.0) {
      const double centre = y0 - yaw_from_copy_rad(f, y0);
      add(0, std::max(y0 - 2.0 * yaw_step, centre - f.yaw_half_range_rad),
          std::min(y0 + 2.0 * yaw_step, centre + f.yaw_half_range_rad), 0.5 * yaw_step, 1e-4);
    }
    if (f.offset_max_m > f.offset_min_m) {
      add(1, f.offset_min_m, f.offset_max_m, 0.25 * (f.offset_max_m - f.offset_min_m), 1e-5);
    }
    if (f.tilt_tolerance_rad > 0.0) {
      const double t = f.tilt_tolerance_rad;
      add(2, -t, t, t / 3.0, 1e-4);
      add(3, -t, t, t / 3.0, 1e-4);
    }
    if (dim_count == 0) {
      s.done = true;
      return;
    }
    if (opts_algorithm != cfg().algorithm) build_opts();
    run_opt = opts[static_cast<std::size_t>(dim_count - 1)];
    last_valid = false;
    nlopt_set_lower_bounds(run_opt, lb.data());
    nlopt_set_upper_bounds(run_opt, ub.data());
    nlopt_set_initial_step(run_opt, dx.data());
    nlopt_set_xtol_abs(run_opt, xtol.data());
    // NLopt counts the replayed evaluations too; the start's own budget is enforced above.
    nlopt_set_maxeval(run_opt, std::clamp(cfg().local_evaluations, 1, kMaxLocalEvaluations));
    nlopt_set_force_stop(run_opt, 0);
    nlopt_srand(static_cast<unsigned long>(cfg().seed));  // determinism (shared/ARCHITECTURE.md)
    double f_opt = 0.0;
    const nlopt_result r = nlopt_optimize(run_opt, x.data(), &f_opt);
    // Forced stop with evaluations left: the slice ended; anything else: the start is finished.
    if (r != NLOPT_FORCED_STOP || s.evals_left <= 0) s.done = true;
    run = nullptr;
  }

  // ---- finish ---------------------------------------------------------------------------

  void choose() {
    int best = -1;
    for (int i = 0; i < start_count; ++i) {
      const Best& b = starts[static_cast<std::size_t>(i)].best;
      if (!b.valid) continue;
      if (best < 0 ||
          b.score.objective > starts[static_cast<std::size_t>(best)].best.score.objective) {
        best = i;
      }
    }
    kept_previous = false;
    if (best >= 0 && req.follow && self->has_previous_) {
      const GraspChoice& prev = self->previous_;
      int incumbent = -1;
      for (int i = 0; i < start_count; ++i) {
        const Start& s = starts[static_cast<std::size_t>(i)];
        if (!s.best.valid || s.origin.family != prev.family || s.origin.branch != prev.branch) {
          continue;
        }
        if (incumbent < 0 || s.best.score.objective >
                                 starts[static_cast<std::size_t>(incumbent)].best.score.objective) {
          incumbent = i;
        }
      }
      if (incumbent >= 0 && incumbent != best &&
          starts[static_cast<std::size_t>(incumbent)].best.score.objective >=
              starts[static_cast<std::size_t>(best)].best.score.objective - cfg().hysteresis) {
        kept_previous = starts[static_cast<std::size_t>(best)].origin.branch != prev.branch;
        best = incumbent;
      }
    }
    if (best < 0) {
      chosen = Best{};
      return;
    }
    chosen = starts[static_cast<std::size_t>(best)].best;
    chosen_family = starts[static_cast<std::size_t>(best)].origin.family;
    chosen_branch = starts[static_cast<std::size_t>(best)].origin.branch;
    finish_copy = 1;
  }

  // The other symmetry copies of an axial family differ in θ6 only: one evaluation each.
  bool copies_left() const {
    return chosen.valid && req.families[chosen_family].axial() &&
           finish_copy < req.families[chosen_family].copies();
  }

  void try_copy() {
    const GraspFamily& f = req.families[chosen_family];
    GraspParams p = chosen.params;
    p.yaw_rad += finish_copy * (kTwoPi / f.copies());
    ++finish_copy;
    spend();
    ConfigScore s;
    double clearance = 0.0;
    if (score_branch(f, p, chosen_branch, s, clearance) && s.failed == Infeasible::kNone &&
        s.objective > chosen.score.objective) {
      chosen = {true, p, s, clearance};
    }
  }

  void publish(GraspChoice& out) const {
    out = GraspChoice{};
    out.evaluations = evaluations;
    if (!chosen.valid) {
      out.status = furthest == Infeasible::kNone ? Infeasible::kUnreachable : furthest;
      return;
    }
    const GraspFamily& f = req.families[chosen_family];
    out.status = Infeasible::kNone;
    out.family = chosen_family;
    out.params = chosen.params;
    out.branch = chosen_branch;
    out.T_base_tcp = grasp_pose(f, req.T_base_object, chosen.params);
    out.T_base_flange = out.T_base_tcp * T_tcp_flange;
    out.T_base_pre_grasp = pre_grasp_pose(f, out.T_base_tcp);
    out.score = chosen.score;
    out.clearance_m = chosen.clearance_m;
    out.angles = grasp_angles(out.T_base_tcp.linear());
    out.kept_previous_branch = kept_previous;
  }
};

GraspSelector::GraspSelector(const robot::ArmModel& model, const robot::ArmFrames& frames,
                             ClearanceModel* clearance, const SelectorConfig& config)
    : model_(&model),
      frames_(frames),
      clearance_(clearance),
      config_(config),
      impl_(std::make_unique<Impl>()) {
  impl_->self = this;
  impl_->T_tcp_flange = frames_.T_flange_tcp.inverse(Eigen::Isometry);
  impl_->build_opts();
}

GraspSelector::~GraspSelector() = default;

int GraspSelector::evaluations_spent() const {
  return impl_->evaluations;
}

bool GraspSelector::start(const GraspRequest& request) {
  if (request.families == nullptr || request.family_count < 1 ||
      request.family_count > kMaxFamilies) {
    return false;
  }
  Impl& s = *impl_;
  s.req = request;
  s.has_current = request.q_current_rad != nullptr;
  if (s.has_current) s.q_current = *request.q_current_rad;
  s.req.q_current_rad = nullptr;  // copied: the caller's vector need not outlive start()
  if (clearance_ != nullptr) clearance_->set_object(request.T_base_object);
  s.phase = Impl::Phase::kPrescreen;
  s.evaluations = 0;
  s.furthest = Infeasible::kNone;
  s.family_index = 0;
  s.point_index = 0;
  for (auto& f : s.kept_count) f.fill(0);
  s.merged_count = 0;
  s.pick_index = 0;
  s.warm_done = false;
  s.start_count = 0;
  s.backup_count = 0;
  s.local_index = 0;
  s.rescued = false;
  s.tried_count = 0;
  s.pending = false;
  s.chosen = {};
  result_ = GraspChoice{};
  return true;
}

StepResult GraspSelector::step(int max_evaluations) {
  Impl& s = *impl_;
  using Phase = Impl::Phase;
  s.slice_left = std::max(1, max_evaluations);
  s.slice_used = 0;
  while (s.phase != Phase::kDone) {
    switch (s.phase) {
      case Phase::kIdle:
        return StepResult::kDone;
      case Phase::kPrescreen:
        if (s.family_index >= s.req.family_count) {
          s.merge_kept();
          s.phase = Phase::kPick;
          break;
        }
        if (s.slice_left <= 0) return StepResult::kWorking;
        s.spend();
        s.prescreen_one();
        break;
      case Phase::kPick:
        if (s.pick_finished()) {
          s.end_pick();
          break;
        }
        if (s.slice_left <= 0) return StepResult::kWorking;
        s.pick_one();
        break;
      case Phase::kLocal: {
        while (s.local_index < s.start_count &&
               s.starts[static_cast<std::size_t>(s.local_index)].done) {
          ++s.local_index;
        }
        if (s.local_index >= s.start_count) {
          s.choose();
          if (!s.chosen.valid && !s.rescued && s.begin_rescue()) break;
          s.phase = Phase::kFinish;
          break;
        }
        if (s.slice_left <= 0) return StepResult::kWorking;
        s.local_run(s.starts[static_cast<std::size_t>(s.local_index)]);
        break;
      }
      case Phase::kFinish:
        if (!s.copies_left()) {
          s.publish(result_);
          if (result_.ok()) {
            previous_ = result_;
            has_previous_ = true;
          }
          s.phase = Phase::kDone;
          break;
        }
        if (s.slice_left <= 0) return StepResult::kWorking;
        s.try_copy();
        break;
      case Phase::kDone:
        break;
    }
  }
  return StepResult::kDone;
}

const GraspChoice& GraspSelector::select(const GraspRequest& request) {
  if (!start(request)) {
    result_ = GraspChoice{};
    return result_;
  }
  while (step(1 << 20) == StepResult::kWorking) {
  }
  return result_;
}

GraspChoice GraspSelector::evaluate(const GraspRequest& request, int family,
                                    const GraspParams& params, int branch) {
  GraspChoice out;
  if (request.families == nullptr || family < 0 || family >= request.family_count) return out;
  Impl& s = *impl_;
  s.req = request;
  s.has_current = request.q_current_rad != nullptr;
  if (s.has_current) s.q_current = *request.q_current_rad;
  s.req.q_current_rad = nullptr;
  if (clearance_ != nullptr) clearance_->set_object(request.T_base_object);
  s.furthest = Infeasible::kNone;
  s.phase = Impl::Phase::kIdle;
  const GraspFamily& f = request.families[family];
  const robot::IkSolutions sol = s.solve(f, params);
  Best best;
  int best_branch = -1;
  for (int k = 0; k < sol.count; ++k) {
    const int b = branch_of(*model_, sol.q[static_cast<std::size_t>(k)]);
    if (branch >= 0 && b != branch) continue;
    ConfigScore sc;
    double clearance = 0.0;
    s.score_solution(sol.q[static_cast<std::size_t>(k)], sc, clearance);
    if (sc.failed != Infeasible::kNone) continue;
    if (!best.valid || sc.objective > best.score.objective) {
      best = {true, params, sc, clearance};
      best_branch = b;
    }
  }
  if (sol.count == 0) s.note_failure(Infeasible::kUnreachable);
  if (!params_within(f, params)) best.valid = false;
  s.chosen = best;
  s.chosen_family = family;
  s.chosen_branch = best_branch;
  s.kept_previous = false;
  s.evaluations = 0;
  s.publish(out);
  return out;
}

}  // namespace labmm::planners::grasp
