// bench_planning: labmm's RRT-Connect and RRT* against OMPL 1.5's RRTConnect and RRTstar, on the
// default lab scene, with the same collision checker (labmm's, wrapped as OMPL's validity
// checker and motion validator at the same 0.05 rad resolution) and the same seeded queries
// (over the table <-> into a shelf). Times are CPU time of the planning thread. OMPL's RRTConnect
// runs as OMPL's own SimpleSetup runs it between queries (one planner, clear(), a new problem,
// setup(), all outside the timed region), with its default range, labmm's step as its range, and
// a sweep of ranges; the headline ratio is against OMPL's best of them.
//
//   bench_planning [--queries N] [--seed S] [--ompl-rrtconnect-s T] [--ompl-rrtstar-s T]
//                  [--rrtstar-iterations N] [--step R]
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "labmm/core/robot/dh_model.hpp"
#include "labmm/planners/collision/arm_collision_checker.hpp"
#include "labmm/planners/collision/robot_link_frames.hpp"
#include "labmm/planners/motion/checker_state_validator.hpp"
#include "labmm/planners/motion/goal_set.hpp"
#include "labmm/planners/motion/path_shortcutter.hpp"
#include "labmm/planners/motion/rrt_connect.hpp"
#include "labmm/planners/motion/rrt_star.hpp"
#include "labmm/planners/motion/time_optimal_trajectory.hpp"
#include "planning_queries.hpp"

#if LABMM_HAVE_OMPL
#include <ompl/base/MotionValidator.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/goals/GoalStates.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>
#endif

namespace col = labmm::planners::collision;
namespace mo = labmm::planners::motion;
using mo::JointVector;

namespace {

double cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto i = static_cast<std::size_t>(std::floor(pos));
  const std::size_t j = std::min(i + 1, v.size() - 1);
  return v[i] + (v[j] - v[i]) * (pos - static_cast<double>(i));
}

struct MethodStats {
  explicit MethodStats(std::string n) : name(std::move(n)) {}
  std::string name;
  int solved = 0;
  std::vector<double> ms;          // planning CPU time, every query (failures: the time spent)
  std::vector<double> raw_len;     // solved queries
  std::vector<double> smooth_len;  // solved queries
  std::vector<double> checks;      // state checks while planning
  std::vector<double> final_cost;  // per query, +inf when unsolved
};

void print(const MethodStats& m, int queries) {
  std::fprintf(stderr,
               "%-18s solved %2d/%d  cpu ms p50 %8.2f p90 %8.2f  length raw p50 %6.2f smoothed p50 "
               "%6.2f  checks p50 %8.0f\n",
               m.name.c_str(), m.solved, queries, quantile(m.ms, 0.5), quantile(m.ms, 0.9),
               quantile(m.raw_len, 0.5), quantile(m.smooth_len, 0.5), quantile(m.checks, 0.5));
}

#if LABMM_HAVE_OMPL
namespace ob = ompl::base;
namespace og = ompl::geometric;

// Stops a planner after budget_s of this thread's CPU time (OMPL's timed condition counts wall
// time, which on a loaded machine gives the peer less CPU than labmm gets).
ob::PlannerTerminationCondition cpu_time_condition(double budget_s, double start) {
  return ob::PlannerTerminationCondition(
      [start, budget_s] { return cpu_ms() - start >= budget_s * 1e3; });
}

JointVector to_eigen(const ob::State* s) {
  const double* v = s->as<ob::RealVectorStateSpace::StateType>()->values;
  JointVector q;
  for (int i = 0; i < 6; ++i) {
    q[i] = v[i];
  }
  return q;
}

// labmm's state validator as OMPL's.
class LabmmValidityChecker final : public ob::StateValidityChecker {
 public:
  LabmmValidityChecker(const ob::SpaceInformationPtr& si, mo::MotionValidator* mv)
      : ob::StateValidityChecker(si), mv_(mv) {}
  bool isValid(const ob::State* s) const override { return mv_->check_state(to_eigen(s)); }

 private:
  mo::MotionValidator* mv_;
};

// labmm's motion validator (same resolution, same bisection order) as OMPL's.
class LabmmMotionValidator final : public ob::MotionValidator {
 public:
  LabmmMotionValidator(const ob::SpaceInformationPtr& si, mo::MotionValidator* mv)
      : ob::MotionValidator(si), mv_(mv) {}
  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    const bool ok = mv_->check_motion(to_eigen(s1), to_eigen(s2));
    ok ? ++valid_ : ++invalid_;
    return ok;
  }
  bool checkMotion(const ob::State* s1, const ob::State* s2,
                   std::pair<ob::State*, double>& last_valid) const override {
    // In order from s1, so that the last valid state is known.
    const JointVector a = to_eigen(s1);
    const JointVector b = to_eigen(s2);
    const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / mv_->resolution_rad())));
    for (int i = 1; i <= n; ++i) {
      if (!mv_->check_state(a + (b - a) * (static_cast<double>(i) / n))) {
        last_valid.second = static_cast<double>(i - 1) / n;
        if (last_valid.first != nullptr) {
          si_->getStateSpace()->interpolate(s1, s2, last_valid.second, last_valid.first);
        }
        ++invalid_;
        return false;
      }
    }
    ++valid_;
    return true;
  }

 private:
  mo::MotionValidator* mv_;
};

struct OmplSetup {
  std::shared_ptr<ob::RealVectorStateSpace> space;
  ob::SpaceInformationPtr si;
};

OmplSetup make_ompl(const mo::JointLimits& limits, mo::MotionValidator* mv) {
  OmplSetup o;
  o.space = std::make_shared<ob::RealVectorStateSpace>(6);
  ob::RealVectorBounds bounds(6);
  for (int i = 0; i < 6; ++i) {
    bounds.setLow(static_cast<unsigned>(i), limits.lower[i]);
    bounds.setHigh(static_cast<unsigned>(i), limits.upper[i]);
  }
  o.space->setBounds(bounds);
  o.si = std::make_shared<ob::SpaceInformation>(o.space);
  o.si->setStateValidityChecker(std::make_shared<LabmmValidityChecker>(o.si, mv));
  o.si->setMotionValidator(std::make_shared<LabmmMotionValidator>(o.si, mv));
  o.si->setup();
  return o;
}

ob::ProblemDefinitionPtr make_problem(const OmplSetup& o, const mo::PlanRequest& request) {
  auto pdef = std::make_shared<ob::ProblemDefinition>(o.si);
  ob::ScopedState<ob::RealVectorStateSpace> start(o.space);
  for (int i = 0; i < 6; ++i) {
    start[static_cast<unsigned>(i)] = request.start[i];
  }
  pdef->addStartState(start);
  auto goal = std::make_shared<ob::GoalStates>(o.si);
  for (const JointVector& g : request.goals) {
    ob::ScopedState<ob::RealVectorStateSpace> s(o.space);
    for (int i = 0; i < 6; ++i) {
      s[static_cast<unsigned>(i)] = g[i];
    }
    goal->addState(s);
  }
  pdef->setGoal(goal);
  pdef->setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(o.si));
  return pdef;
}

// One configuration of OMPL's RRTConnect. Reused (as labmm's planners are, and as OMPL's own
// SimpleSetup does between queries: clear(), a new problem, setup()), everything but solve() runs
// outside the timed region; `fresh` builds a new planner per query instead (the benchmark's old
// set-up, kept to show what it cost). range_rad 0: OMPL's default (0.2 × the space's extent).
struct OmplRc {
  OmplRc(std::string name, double range, bool fresh_planner)
      : stats(std::move(name)), range_rad(range), fresh(fresh_planner) {}
  MethodStats stats;
  double range_rad;
  bool fresh;
  std::shared_ptr<og::RRTConnect> planner;
};

void run_ompl_rrtconnect(OmplRc& o, const OmplSetup& setup, const mo::PlanRequest& request,
                         double budget_s, const mo::MotionValidator& mv) {
  auto pdef = make_problem(setup, request);
  if (o.fresh || !o.planner) {
    o.planner = std::make_shared<og::RRTConnect>(setup.si);
    if (o.range_rad > 0.0) o.planner->setRange(o.range_rad);
  } else {
    o.planner->clear();
  }
  o.planner->setProblemDefinition(pdef);
  o.planner->setup();
  const std::uint64_t c0 = mv.state_checks();
  const double t0 = cpu_ms();
  const ob::PlannerStatus st = o.planner->solve(cpu_time_condition(budget_s, t0));
  const double t1 = cpu_ms();
  o.stats.ms.push_back(t1 - t0);
  o.stats.checks.push_back(static_cast<double>(mv.state_checks() - c0));
  if (st == ob::PlannerStatus::EXACT_SOLUTION) {
    ++o.stats.solved;
    auto* path = pdef->getSolutionPath()->as<og::PathGeometric>();
    o.stats.raw_len.push_back(path->length());
    og::PathSimplifier simplifier(setup.si);
    simplifier.reduceVertices(*path);
    simplifier.shortcutPath(*path);
    o.stats.smooth_len.push_back(path->length());
    o.stats.final_cost.push_back(path->length());
  } else {
    o.stats.final_cost.push_back(std::numeric_limits<double>::infinity());
  }
}

#endif

struct Args {
  int queries = 50;
  std::uint64_t seed = 2026;
  double ompl_rrtconnect_s = 5.0;
  double ompl_rrtstar_s = 1.0;
  std::uint64_t rrtstar_iterations = 4000;
  double step = 1.5;
};

Args parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i];
    const char* v = argv[i + 1];
    if (k == "--queries") {
      a.queries = std::atoi(v);
    } else if (k == "--seed") {
      a.seed = std::strtoull(v, nullptr, 10);
    } else if (k == "--ompl-rrtconnect-s") {
      a.ompl_rrtconnect_s = std::atof(v);
    } else if (k == "--ompl-rrtstar-s") {
      a.ompl_rrtstar_s = std::atof(v);
    } else if (k == "--rrtstar-iterations") {
      a.rrtstar_iterations = std::strtoull(v, nullptr, 10);
    } else if (k == "--step") {
      a.step = std::atof(v);
    } else {
      std::fprintf(stderr, "bench_planning: unknown option %s\n", k.c_str());
      std::exit(2);
    }
  }
  return a;
}

}  // namespace

int main(int argc, char** argv) {
  const Args args = parse(argc, argv);
  const labmm::core::robot::ArmModel arm = labmm::core::robot::ur5e_model();
  const col::CollisionWorld world(col::default_lab_scene());
  const col::ArmCapsuleModel capsules = col::ArmCapsuleModel::ur5e();
  const col::RobotLinkFrames frames(arm);
  col::ArmCollisionChecker checker(world, capsules, frames);
  const mo::JointLimits limits = mo::ur_planning_limits();
  mo::CheckerStateValidator states(checker, limits);
  mo::MotionValidator mv(states, mo::kDefaultResolutionRad);

  const auto queries =
      labmm::bench::make_planning_queries(arm, checker, limits, args.queries, args.seed);
  const int n = static_cast<int>(queries.size());
  std::fprintf(stderr, "bench_planning: %d queries (seed %llu), resolution %.3f rad\n", n,
               static_cast<unsigned long long>(args.seed), mv.resolution_rad());

  MethodStats rc{"labmm RRT-Connect"};
  MethodStats rs{"labmm RRT*"};
  MethodStats ors{"OMPL RRTstar"};
  std::vector<double> topp_ms;
  std::vector<double> durations;
  std::vector<double> replan_ms;
  std::vector<double> shortcut_ms;
  int replans_solved = 0;

#if LABMM_HAVE_OMPL
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  ompl::RNG::setSeed(args.seed);
  const OmplSetup ompl_setup = make_ompl(limits, &mv);
  // OMPL's RRTConnect: its default range, labmm's step, and a sweep; OMPL's best of them is the
  // peer of the headline ratio. The fresh-per-query default is the old set-up, side by side.
  std::vector<OmplRc> ompl_rc;
  ompl_rc.emplace_back("OMPL RC fresh dflt", 0.0, true);
  ompl_rc.emplace_back("OMPL RC default", 0.0, false);
  ompl_rc.emplace_back("OMPL RC same step", args.step, false);
  for (const double r : {0.5, 1.0, 2.0, 3.0}) {
    if (std::abs(r - args.step) > 1e-9) {
      ompl_rc.emplace_back("OMPL RC range " + std::to_string(r).substr(0, 3), r, false);
    }
  }
  {
    og::RRTConnect probe(ompl_setup.si);
    probe.setup();
    std::fprintf(stderr, "OMPL RRTConnect default range %.3f rad; labmm step %.3f rad\n",
                 probe.getRange(), args.step);
  }
#endif

  // One planner per method for the whole run, as the planning task owns one: start() reuses the
  // reserved tree storage, so no query pays for allocating it.
  mo::RrtConnectConfig rc_cfg;
  rc_cfg.step_rad = args.step;
  mo::RrtConnect rc_planner(mv, limits, rc_cfg);
  mo::RrtConnect rc_replanner(mv, limits, rc_cfg);
  mo::RrtStarConfig rs_cfg;
  rs_cfg.step_rad = args.step;
  rs_cfg.max_iterations = args.rrtstar_iterations;
  mo::RrtStar rs_planner(mv, limits, rs_cfg);

  for (int qi = 0; qi < n; ++qi) {
    const mo::PlanRequest& request = queries[static_cast<std::size_t>(qi)].request;
    const std::uint64_t seed = args.seed * 1000 + static_cast<std::uint64_t>(qi);

    // labmm RRT-Connect.
    {
      mo::RrtConnect& planner = rc_planner;
      const std::uint64_t c0 = mv.state_checks();
      const double t0 = cpu_ms();
      mo::PlannerStatus st = planner.start(request, seed);
      while (st == mo::PlannerStatus::kRunning) {
        st = planner.step(64);
      }
      const double t1 = cpu_ms();
      rc.ms.push_back(t1 - t0);
      rc.checks.push_back(static_cast<double>(mv.state_checks() - c0));
      if (st == mo::PlannerStatus::kSolved) {
        ++rc.solved;
        mo::Path path = planner.path();
        rc.raw_len.push_back(mo::path_length(path));
        const double s0 = cpu_ms();
        mo::shortcut_path(path, mv, seed);
        shortcut_ms.push_back(cpu_ms() - s0);
        rc.smooth_len.push_back(mo::path_length(path));
        rc.final_cost.push_back(mo::path_length(path));
        mo::TimeOptimalTrajectory traj;
        const double p0 = cpu_ms();
        traj.build(path, mo::TrajectoryLimits{});
        topp_ms.push_back(cpu_ms() - p0);
        durations.push_back(traj.duration_s());
        // Replanning while following: from the state halfway along, to the same goals,
        // RRT-Connect + shortcutting + time parameterisation (what the planning task does).
        const double r0 = cpu_ms();
        mo::PlanRequest again{traj.sample(0.5 * traj.duration_s()).q_rad, request.goals};
        mo::RrtConnect& replanner = rc_replanner;
        mo::PlannerStatus rst = replanner.start(again, seed + 1);
        while (rst == mo::PlannerStatus::kRunning) {
          rst = replanner.step(64);
        }
        if (rst == mo::PlannerStatus::kSolved) {
          mo::Path rp = replanner.path();
          mo::shortcut_path(rp, mv, seed + 1);
          mo::TimeOptimalTrajectory rt;
          rt.build(rp, mo::TrajectoryLimits{});
          ++replans_solved;
        }
        replan_ms.push_back(cpu_ms() - r0);
      } else {
        rc.final_cost.push_back(std::numeric_limits<double>::infinity());
      }
    }
    // labmm RRT*.
    {
      mo::RrtStar& planner = rs_planner;
      const std::uint64_t c0 = mv.state_checks();
      const double t0 = cpu_ms();
      planner.start(request, seed);
      const mo::PlannerStatus st = planner.finish();
      const double t1 = cpu_ms();
      rs.ms.push_back(t1 - t0);
      rs.checks.push_back(static_cast<double>(mv.state_checks() - c0));
      if (st == mo::PlannerStatus::kSolved && t1 - t0 <= 1000.0) {
        ++rs.solved;
        mo::Path path = planner.path();
        rs.raw_len.push_back(mo::path_length(path));
        mo::shortcut_path(path, mv, seed);
        rs.smooth_len.push_back(mo::path_length(path));
        rs.final_cost.push_back(mo::path_length(path));
      } else {
        rs.final_cost.push_back(std::numeric_limits<double>::infinity());
      }
    }
#if LABMM_HAVE_OMPL
    // OMPL RRTConnect in each configuration (the order rotated per query, so that none always
    // runs first on a fresh query), then OMPL's simplifier.
    for (std::size_t k = 0; k < ompl_rc.size(); ++k) {
      OmplRc& o = ompl_rc[(k + static_cast<std::size_t>(qi)) % ompl_rc.size()];
      run_ompl_rrtconnect(o, ompl_setup, request, args.ompl_rrtconnect_s, mv);
    }
    // OMPL RRTstar, defaults, for a fixed CPU budget (1 s: the time labmm RRT* must stay within).
    {
      auto pdef = make_problem(ompl_setup, request);
      auto planner = std::make_shared<og::RRTstar>(ompl_setup.si);
      planner->setProblemDefinition(pdef);
      planner->setup();
      const std::uint64_t c0 = mv.state_checks();
      const double t0 = cpu_ms();
      const ob::PlannerStatus st = planner->solve(cpu_time_condition(args.ompl_rrtstar_s, t0));
      const double t1 = cpu_ms();
      ors.ms.push_back(t1 - t0);
      ors.checks.push_back(static_cast<double>(mv.state_checks() - c0));
      if (st == ob::PlannerStatus::EXACT_SOLUTION) {
        ++ors.solved;
        auto* path = pdef->getSolutionPath()->as<og::PathGeometric>();
        ors.raw_len.push_back(path->length());
        og::PathSimplifier simplifier(ompl_setup.si);
        simplifier.reduceVertices(*path);
        simplifier.shortcutPath(*path);
        ors.smooth_len.push_back(path->length());
        ors.final_cost.push_back(path->length());
      } else {
        ors.final_cost.push_back(std::numeric_limits<double>::infinity());
      }
    }
#endif
    std::fprintf(
        stderr, "query %2d %-15s goals %d  rc %7.2f ms  rrt* %7.2f ms%s\n", qi,
        queries[static_cast<std::size_t>(qi)].kind.c_str(), static_cast<int>(request.goals.size()),
        rc.ms.back(), rs.ms.back(),
#if LABMM_HAVE_OMPL
        (std::string("  ompl rc (same step) ") + std::to_string(ompl_rc[2].stats.ms.back()) + " ms")
            .c_str()
#else
        ""
#endif
    );
  }

  std::vector<const MethodStats*> methods = {&rc, &rs, &ors};
#if LABMM_HAVE_OMPL
  for (const OmplRc& o : ompl_rc) methods.push_back(&o.stats);
  // OMPL's best RRTConnect: the most queries solved, then the lowest median time.
  const OmplRc* best_rc = nullptr;
  const OmplRc* same_rc = nullptr;
  for (const OmplRc& o : ompl_rc) {
    if (!o.fresh && std::abs(o.range_rad - args.step) < 1e-9) same_rc = &o;
    if (o.fresh) continue;
    if (best_rc == nullptr || o.stats.solved > best_rc->stats.solved ||
        (o.stats.solved == best_rc->stats.solved &&
         quantile(o.stats.ms, 0.5) < quantile(best_rc->stats.ms, 0.5))) {
      best_rc = &o;
    }
  }
  const MethodStats& orc = best_rc->stats;
  std::fprintf(stderr, "OMPL's best RRTConnect: %s\n", orc.name.c_str());
#endif
  for (const MethodStats* m : methods) {
    if (!m->ms.empty()) {
      print(*m, n);
    }
  }
  // RRT*'s cost against the best any method found, per query.
  std::vector<double> ratio;
  for (int qi = 0; qi < n; ++qi) {
    double best = std::numeric_limits<double>::infinity();
    for (const MethodStats* m : methods) {
      if (static_cast<int>(m->final_cost.size()) > qi) {
        best = std::min(best, m->final_cost[static_cast<std::size_t>(qi)]);
      }
    }
    const double mine = rs.final_cost[static_cast<std::size_t>(qi)];
    if (std::isfinite(mine) && std::isfinite(best) && best > 0.0) {
      ratio.push_back(mine / best);
    }
  }
  std::fprintf(stderr, "shortcut ms p50 %.2f, TOPP ms p50 %.2f, trajectory s p50 %.2f\n",
               quantile(shortcut_ms, 0.5), quantile(topp_ms, 0.5), quantile(durations, 0.5));

  const double fn = static_cast<double>(n);
  std::printf("RESULT rrtconnect_success %.3f fraction\n", rc.solved / fn);
  std::printf("RESULT rrtstar_success %.3f fraction\n", rs.solved / fn);
  std::printf("RESULT rrtconnect_ms_p50 %.3f ms\n", quantile(rc.ms, 0.5));
  std::printf("RESULT rrtconnect_ms_p90 %.3f ms\n", quantile(rc.ms, 0.9));
  std::printf("RESULT rrtconnect_checks_p50 %.0f checks\n", quantile(rc.checks, 0.5));
  std::printf("RESULT rrtconnect_length_raw_p50 %.3f rad\n", quantile(rc.raw_len, 0.5));
  std::printf("RESULT rrtconnect_length_smoothed_p50 %.3f rad\n", quantile(rc.smooth_len, 0.5));
  std::printf("RESULT rrtstar_ms_p50 %.3f ms\n", quantile(rs.ms, 0.5));
  std::printf("RESULT rrtstar_ms_p90 %.3f ms\n", quantile(rs.ms, 0.9));
  std::printf("RESULT rrtstar_ms_max %.3f ms\n",
              rs.ms.empty() ? 0.0 : *std::max_element(rs.ms.begin(), rs.ms.end()));
  std::printf("RESULT rrtstar_length_raw_p50 %.3f rad\n", quantile(rs.raw_len, 0.5));
  std::printf("RESULT rrtstar_length_smoothed_p50 %.3f rad\n", quantile(rs.smooth_len, 0.5));
  std::printf("RESULT replan_ms_p50 %.3f ms\n", quantile(replan_ms, 0.5));
  std::printf("RESULT replan_ms_p90 %.3f ms\n", quantile(replan_ms, 0.9));
  std::printf("RESULT replan_success %.3f fraction\n",
              rc.solved > 0 ? replans_solved / static_cast<double>(rc.solved) : 0.0);
  std::printf("RESULT topp_ms_p50 %.3f ms\n", quantile(topp_ms, 0.5));
  std::printf("RESULT trajectory_duration_s_p50 %.3f s\n", quantile(durations, 0.5));
#if LABMM_HAVE_OMPL
  std::printf("RESULT ompl_rrtconnect_success %.3f fraction\n", orc.solved / fn);
  std::printf("RESULT ompl_rrtconnect_ms_p50 %.3f ms\n", quantile(orc.ms, 0.5));
  std::printf("RESULT ompl_rrtconnect_ms_p90 %.3f ms\n", quantile(orc.ms, 0.9));
  std::printf("RESULT ompl_rrtconnect_checks_p50 %.0f checks\n", quantile(orc.checks, 0.5));
  std::printf("RESULT ompl_rrtconnect_length_raw_p50 %.3f rad\n", quantile(orc.raw_len, 0.5));
  std::printf("RESULT ompl_rrtconnect_length_smoothed_p50 %.3f rad\n",
              quantile(orc.smooth_len, 0.5));
  std::printf("RESULT ompl_rrtstar_success %.3f fraction\n", ors.solved / fn);
  std::printf("RESULT ompl_rrtstar_ms_p50 %.3f ms\n", quantile(ors.ms, 0.5));
  std::printf("RESULT ompl_rrtstar_length_raw_p50 %.3f rad\n", quantile(ors.raw_len, 0.5));
  // Each OMPL RRTConnect configuration, then the ratios: against OMPL's best (the headline), the
  // same range as labmm's step, and the old fresh-planner default set-up (for comparison).
  for (const OmplRc& o : ompl_rc) {
    std::string key = o.fresh ? "fresh_default" : o.range_rad > 0.0 ? "range_" : "default";
    if (!o.fresh && o.range_rad > 0.0) {
      char buf[16];
      std::snprintf(buf, sizeof buf, "%.1f", o.range_rad);
      key += buf;
      std::replace(key.begin(), key.end(), '.', 'p');
    }
    std::printf("RESULT ompl_rrtconnect_%s_success %.3f fraction\n", key.c_str(),
                o.stats.solved / fn);
    std::printf("RESULT ompl_rrtconnect_%s_ms_p50 %.3f ms\n", key.c_str(),
                quantile(o.stats.ms, 0.5));
    std::printf("RESULT ompl_rrtconnect_%s_ms_p90 %.3f ms\n", key.c_str(),
                quantile(o.stats.ms, 0.9));
  }
  std::printf("RESULT rrtconnect_median_vs_ompl %.3f x\n",
              quantile(rc.ms, 0.5) / quantile(orc.ms, 0.5));
  std::printf("RESULT rrtconnect_p90_vs_ompl %.3f x\n",
              quantile(rc.ms, 0.9) / quantile(orc.ms, 0.9));
  std::printf("RESULT rrtconnect_median_vs_ompl_same_range %.3f x\n",
              quantile(rc.ms, 0.5) / quantile(same_rc->stats.ms, 0.5));
  std::printf("RESULT rrtconnect_median_vs_ompl_fresh_default %.3f x\n",
              quantile(rc.ms, 0.5) / quantile(ompl_rc[0].stats.ms, 0.5));
#endif
  std::printf("RESULT rrtstar_cost_vs_best %.3f x\n", quantile(ratio, 0.5));
  std::printf("RESULT rrtstar_cost_vs_best_p90 %.3f x\n", quantile(ratio, 0.9));
  std::printf("RESULT rrtstar_cost_vs_best_max %.3f x\n",
              ratio.empty() ? 0.0 : *std::max_element(ratio.begin(), ratio.end()));
  return 0;
}
