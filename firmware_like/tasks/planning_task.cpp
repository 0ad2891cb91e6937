#include "tasks/planning_task.hpp"

#include <algorithm>

#include "labmm/core/robot/branch_selection.hpp"
#include "labmm/core/robot/inverse_kinematics.hpp"
#include "labmm/planners/collision/arm_capsule_model.hpp"
#include "labmm/planners/collision/arm_collision_checker.hpp"
#include "labmm/planners/collision/collision_world.hpp"
#include "labmm/planners/collision/robot_link_frames.hpp"
#include "labmm/planners/grasp/grasp_selector.hpp"
#include "labmm/planners/grasp/scene_clearance.hpp"
#include "labmm/planners/motion/checker_state_validator.hpp"
#include "labmm/planners/motion/motion_planner.hpp"
#include "mission/pose_codec.hpp"

namespace labmm::firmware {

namespace rt = core::runtime;
namespace robot = core::robot;
namespace col = planners::collision;
namespace mo = planners::motion;
namespace grasp = planners::grasp;

struct PlanningTask::Planning {
  Planning(const robot::ArmModel& model, const PlanningSetup& setup)
      : world(setup.scene),
        capsules(col::ArmCapsuleModel::for_arm(model, tool(setup))),
        frames(model),
        checker(world, capsules, frames),
        limits(mo::ur_planning_limits()),
        states(checker, limits),
        planner(states, limits, config(model, setup)) {}
  static col::ToolGeometry tool(const PlanningSetup& s) {
    col::ToolGeometry t;
    t.hand_yaw_rad = s.hand_yaw_rad;
    return t;
  }
  static mo::MotionPlannerConfig config(const robot::ArmModel& model, const PlanningSetup& s) {
    mo::MotionPlannerConfig c;
    c.seed = s.seed;
    c.expansions_per_step = s.expansions_per_step;
    c.rrt_connect.max_expansions = s.max_expansions;
    c.trajectory.velocity_rad_s = model.qd_max_rad_s;
    return c;
  }
  col::CollisionWorld world;
  col::ArmCapsuleModel capsules;
  col::RobotLinkFrames frames;
  col::ArmCollisionChecker checker;
  mo::JointLimits limits;
  mo::CheckerStateValidator states;
  mo::MotionPlanner planner;
  std::vector<mo::JointVector> goals;
};

PlanningTask::PlanningTask(const robot::ArmModel& model, PlanningSetup setup,
                           const PlanningRequestTopic& planning_request,
                           GraspChoiceTopic& grasp_choice, GraspResultTopic& grasp_result,
                           PlanResultTopic& plan_result)
    : model_(model),
      setup_(std::move(setup)),
      planning_request_(planning_request),
      grasp_choice_(grasp_choice, "planning"),
      grasp_result_(grasp_result, "planning"),
      plan_result_(plan_result, "planning") {
  planning_ = std::make_unique<Planning>(model_, setup_);
  // The grasp is held to the same scene and arm model the planner plans in (issue #9), with the
  // fingers allowed down to the object's support.
  clearance_ =
      std::make_unique<grasp::SceneClearance>(setup_.scene, planning_->capsules, planning_->frames);
  grasp::SelectorConfig cfg;
  cfg.seed = setup_.seed;
  selector_ = std::make_unique<grasp::GraspSelector>(model_, setup_.frames, clearance_.get(), cfg);
  planning_->goals.reserve(64);
}

PlanningTask::~PlanningTask() = default;

void PlanningTask::finish_grasp(const rt::Tick& tick) {
  const grasp::GraspChoice& c = selector_->result();
  rt::GraspChoiceMsg m;
  m.stamp_ns = tick.release_ns;
  m.object_stamp_ns = request_.stamp_ns;
  m.status = static_cast<std::uint8_t>(c.ok() ? rt::GraspChoiceMsg::kOk
                                              : static_cast<rt::GraspChoiceMsg::Status>(c.status));
  m.branch = static_cast<std::int8_t>(c.branch);
  m.kept_previous_branch = c.kept_previous_branch ? 1 : 0;
  m.evaluations = static_cast<std::uint16_t>(std::min(c.evaluations, 65535));
  m.T_base_tcp = mission::to_row_major(c.T_base_tcp);
  m.T_base_pre_grasp = mission::to_row_major(c.T_base_pre_grasp);
  m.q_rad = mission::to_array(c.score.q_rad);
  m.opening_m = setup_.family.opening_m;
  m.manipulability = c.score.manipulability;
  m.min_singularity_factor = c.score.margins.min_normalised;
  m.joint_limit_margin_rad = c.score.joint_limit_margin_rad;
  m.clearance_m = c.clearance_m;
  m.psi_rad = c.angles.psi_rad;
  m.theta_rad = c.angles.theta_rad;
  m.phi_rad = c.angles.phi_rad;
  grasp_choice_.publish(tick, m);

  rt::GraspResultMsg r;
  r.stamp_ns = tick.release_ns;
  r.seq = request_.seq;
  r.status = c.ok() ? rt::PlanningStatus::kDone : rt::PlanningStatus::kFailed;
  r.slices = slices_;
  if (c.ok()) {
    // The pre-grasp joints: the flange pose of the pre-grasp TCP, on the branch nearest to the
    // grasp itself, so the straight approach stays on one branch.
    const robot::Pose flange = c.T_base_pre_grasp * setup_.frames.T_flange_tcp.inverse();
    const robot::IkSolutions sols = robot::solve_ik(model_, flange, c.score.q_rad[5]);
    const robot::NearestBranch nb =
        robot::nearest_branch(model_, sols, c.score.q_rad, robot::default_branch_weights());
    r.pre_grasp_ok = nb.index >= 0;
    if (r.pre_grasp_ok) r.pre_grasp_q_rad = mission::to_array(nb.q);
    if (!r.pre_grasp_ok) r.status = rt::PlanningStatus::kFailed;
  }
  grasp_result_.publish(tick, r);
}

void PlanningTask::finish_plan(const rt::Tick& tick, bool solved) {
  const mo::PlanResult& res = planning_->planner.result();
  rt::PlanResultMsg m;
  m.stamp_ns = tick.release_ns;
  m.seq = request_.seq;
  m.planner_status = static_cast<std::uint8_t>(res.status);
  m.slices = slices_;
  m.status = rt::PlanningStatus::kFailed;
  if (solved && !res.path.empty()) {
    // Waypoints after the start (the arm is there), at most kMaxWaypoints: a longer shortcut
    // path is refused rather than cut (it never is in the lab scene: a handful of corners).
    const std::size_t n = res.path.size() - 1;
    if (n <= m.waypoints.size()) {
      for (std::size_t i = 0; i < n; ++i)
        for (int j = 0; j < 6; ++j)
          m.waypoints[i][static_cast<std::size_t>(j)] = res.path[i + 1][j];
      m.waypoint_count = static_cast<std::uint8_t>(n);
      m.length_rad = res.length_rad;
      m.status = rt::PlanningStatus::kDone;
    }
  }
  plan_result_.publish(tick, m);
}

void PlanningTask::step(const rt::Tick& tick) {
  rt::PlanningRequestMsg req;
  if (planning_request_.read(tick, req) && req.seq != request_.seq) {
    request_ = req;
    slices_ = 0;
    busy_ = false;
    q_current_ = mission::to_joints(req.q_start_rad);
    if (req.kind == rt::PlanningKind::kSelectGrasp) {
      grasp::GraspRequest g;
      g.T_base_object = mission::from_row_major(req.T_base_object);
      g.families = &setup_.family;
      g.family_count = 1;
      g.q_current_rad = &q_current_;
      g.follow = req.follow;
      busy_ = selector_->start(g);
      if (!busy_) finish_grasp(tick);
    } else if (req.kind == rt::PlanningKind::kPlanToJoints) {
      planning_->goals.clear();
      planning_->goals.push_back(mission::to_joints(req.q_goal_rad));
      const mo::PlannerStatus s = planning_->planner.begin({q_current_, planning_->goals});
      busy_ = s == mo::PlannerStatus::kRunning;
      if (!busy_) finish_plan(tick, s == mo::PlannerStatus::kSolved);
    }
    return;  // the first slice runs at the next release: one bounded piece of work per release
  }
  if (!busy_) return;
  ++slices_;
  if (request_.kind == rt::PlanningKind::kSelectGrasp) {
    if (selector_->step(setup_.grasp_evaluations_per_step) == grasp::StepResult::kDone) {
      busy_ = false;
      finish_grasp(tick);
    }
  } else {
    const mo::PlannerStatus s = planning_->planner.step();
    if (s != mo::PlannerStatus::kRunning) {
      busy_ = false;
      finish_plan(tick, s == mo::PlannerStatus::kSolved);
    }
  }
}

}  // namespace labmm::firmware
