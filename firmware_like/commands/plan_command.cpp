// labmm plan --scene S.yaml --from "q1 … q6" (--to "q1 … q6" | --to-pose "16 numbers")
//            [--planner rrtconnect|rrtstar] [--seed N] [--frame flange|tcp] [--iterations N]
//            [--accel A] [--resolution R] [--samples] --json
//   → {"status", "waypoints", "duration_s", "planning_time_ms", "collision_checks", …}
// Without --scene the built-in lab scene (tests/data/planners/lab_scene.yaml) is used.
// Exit codes: 0 a path; 1 start or goal in collision, pose unreachable, no path within the
// budget (the JSON is still printed with the status); 2 bad input, naming the argument.
#include <chrono>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "commands/commands.hpp"
#include "commands/json_error.hpp"
#include "commands/option_checks.hpp"
#include "commands/robot_cli.hpp"
#include "config/scene_config.hpp"
#include "labmm/core/robot/frames.hpp"
#include "labmm/planners/collision/arm_collision_checker.hpp"
#include "labmm/planners/collision/robot_link_frames.hpp"
#include "labmm/planners/motion/checker_state_validator.hpp"
#include "labmm/planners/motion/goal_set.hpp"
#include "labmm/planners/motion/motion_planner.hpp"

namespace labmm::firmware {

namespace {

namespace col = planners::collision;
namespace mo = planners::motion;

nlohmann::json joints_json(const mo::JointVector& q) {
  return std::vector<double>(q.data(), q.data() + q.size());
}

// "capsule 'gripper' vs 'table_top'" or "capsules 'forearm' and 'shoulder'".
std::string describe(const col::ArmCollisionChecker& checker, const col::CollisionReport& r) {
  if (!r.collision) {
    return "";
  }
  const std::string a(checker.model().capsule(r.capsule).name);
  if (r.other_capsule >= 0) {
    return "self-collision: '" + a + "' and '" +
           std::string(checker.model().capsule(r.other_capsule).name) + "'";
  }
  return "'" + a + "' hits '" +
         (r.object >= 0 ? checker.world().object_name(r.object) : std::string("?")) + "'";
}

// --accel: below 0.01 rad/s^2 a move across the joint range lasts minutes and its 500 Hz samples
// run into the millions; 40 rad/s^2 is above any UR joint's acceleration limit.
constexpr double kMinAccelRadS2 = 0.01;
constexpr double kMaxAccelRadS2 = 40.0;
constexpr std::uint64_t kMaxIterations = 100000;

}  // namespace

void add_plan_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("plan", "Plan a collision-free, time-parameterised arm motion");
  struct Options {
    std::string scene;
    std::string from;
    std::string to;
    std::string to_pose;
    std::string planner = "rrtconnect";
    std::string frame = "flange";
    std::string model = "ur5e";
    std::uint64_t seed = 1;
    std::uint64_t iterations = 0;
    double accel = 4.0;
    double resolution = mo::kDefaultResolutionRad;
    bool samples = false;
    bool json = false;
  };
  auto opt = std::make_shared<Options>();
  cmd->add_option("--scene", opt->scene, "Scene YAML (default: the built-in lab scene)");
  cmd->add_option("--from", opt->from, "Start joint angles, 6 numbers (rad)")->required();
  auto* to = cmd->add_option("--to", opt->to, "Goal joint angles, 6 numbers (rad)");
  auto* to_pose = cmd->add_option("--to-pose", opt->to_pose,
                                  "Goal pose, 16 numbers row-major in the DH base frame");
  to->excludes(to_pose);
  cmd->add_option("--planner", opt->planner, "rrtconnect (default) or rrtstar");
  cmd->add_option("--seed", opt->seed, "Random seed (the same seed gives the same plan)")
      ->check(option_checks::whole_in(0, UINT64_MAX));
  cmd->add_option("--frame", opt->frame, "Frame of --to-pose: flange (default) or tcp");
  cmd->add_option("--model", opt->model, "Arm model: ur5e (default) or ur5");
  // RRT*'s neighbour search is linear in the tree: 100,000 iterations take minutes already.
  cmd->add_option("--iterations", opt->iterations,
                  "Budget: RRT* iterations / RRT-Connect expansions (default per planner)")
      ->check(option_checks::whole_in(1, kMaxIterations));
  cmd->add_option("--accel", opt->accel, "Joint acceleration limit (rad/s^2, default 4)")
      ->check(option_checks::finite_in(kMinAccelRadS2, kMaxAccelRadS2));
  cmd->add_option("--resolution", opt->resolution, "Motion check resolution (rad, default 0.05)")
      ->check(option_checks::finite_in(mo::kMinResolutionRad, mo::kMaxResolutionRad));
  cmd->add_flag("--samples", opt->samples, "Include the 500 Hz trajectory samples");
  cmd->add_flag("--json", opt->json, "One JSON document on stdout");
  cmd->callback([opt, &exit_code] {
    namespace robot = core::robot;
    try {
      if (opt->to.empty() == opt->to_pose.empty()) {
        throw robot_cli::BadInput("--to or --to-pose: give exactly one goal");
      }
      if (opt->planner != "rrtconnect" && opt->planner != "rrtstar") {
        throw robot_cli::BadInput("--planner: unknown planner '" + opt->planner +
                                  "' (expected rrtconnect or rrtstar)");
      }
      const robot::ArmModel model = robot_cli::parse_model(opt->model);
      const mo::JointVector start = robot_cli::parse_joints(opt->from, "--from");
      col::Scene scene;
      try {
        scene = opt->scene.empty() ? col::default_lab_scene() : config::load_scene_file(opt->scene);
      } catch (const config::SceneError& e) {
        throw robot_cli::BadInput(e.what());
      }
      const mo::JointLimits limits = mo::ur_planning_limits();
      std::vector<mo::JointVector> goals;
      if (!opt->to.empty()) {
        goals.push_back(robot_cli::parse_joints(opt->to, "--to"));
      } else {
        const robot::Pose T_in = robot_cli::parse_pose(opt->to_pose, "--to-pose");
        const auto frame = robot::frame_by_name(opt->frame);
        if (!frame || (*frame != robot::Frame::kFlange && *frame != robot::Frame::kTcp)) {
          throw robot_cli::BadInput("--frame: unknown frame '" + opt->frame +
                                    "' (expected flange or tcp)");
        }
        const robot::Pose T = robot::flange_target_for(robot::ArmFrames{}, T_in, *frame);
        goals = mo::goals_from_pose(model, T, start, limits);
      }

      const col::CollisionWorld world(scene);
      const col::ArmCapsuleModel capsules = col::ArmCapsuleModel::for_arm(model);
      const col::RobotLinkFrames frames(model);
      col::ArmCollisionChecker checker(world, capsules, frames);
      mo::CheckerStateValidator states(checker, limits);
      mo::MotionPlannerConfig config;
      config.kind =
          opt->planner == "rrtstar" ? mo::PlannerKind::kRrtStar : mo::PlannerKind::kRrtConnect;
      config.seed = opt->seed;
      config.resolution_rad = opt->resolution;
      config.trajectory.acceleration_rad_s2 = mo::JointVector::Constant(opt->accel);
      config.trajectory.velocity_rad_s = model.qd_max_rad_s;
      if (opt->iterations > 0) {
        config.rrt_star.max_iterations = opt->iterations;
        config.rrt_connect.max_expansions = opt->iterations;
      }
      mo::MotionPlanner planner(states, limits, config);

      nlohmann::json out = {{"planner", opt->planner},
                            {"seed", opt->seed},
                            {"scene", scene.name},
                            {"start", joints_json(start)},
                            {"goal_count", goals.size()}};
      std::string status;
      std::string detail;
      if (goals.empty()) {
        status = "unreachable";
        detail = "--to-pose: no IK solution within the joint limits";
      } else {
        const auto t0 = std::chrono::steady_clock::now();
        const mo::PlanResult& r = planner.plan({start, goals});
        const auto t1 = std::chrono::steady_clock::now();
        out["planning_time_ms"] = std::chrono::duration<double, std::milli>(t1 - t0).count();
        out["collision_checks"] = r.state_checks;
        out["expansions"] = r.planner_stats.expansions;
        switch (r.status) {
          case mo::PlannerStatus::kSolved: {
            status = "solved";
            nlohmann::json wps = nlohmann::json::array();
            for (const auto& q : r.path) {
              wps.push_back(joints_json(q));
            }
            out["waypoints"] = wps;
            out["raw_waypoint_count"] = r.raw_path.size();
            out["raw_path_length_rad"] = r.raw_length_rad;
            out["path_length_rad"] = r.length_rad;
            out["goal"] = joints_json(r.path.back());
            out["duration_s"] = r.trajectory.duration_s();
            out["blend_deviation_rad"] = r.blend_deviation_rad;
            const auto samples = r.trajectory.sample_uniform(0.002);
            out["sample_period_s"] = 0.002;
            out["sample_count"] = samples.size();
            if (opt->samples) {
              nlohmann::json js = nlohmann::json::array();
              for (const auto& s : samples) {
                js.push_back({{"t_s", s.t_s},
                              {"q_rad", joints_json(s.q_rad)},
                              {"qd_rad_s", joints_json(s.qd_rad_s)}});
              }
              out["samples"] = js;
            }
            break;
          }
          case mo::PlannerStatus::kStartInvalid:
            status = "start_in_collision";
            detail = limits.contains(start) ? describe(checker, checker.report(start))
                                            : "--from: outside the joint limits";
            break;
          case mo::PlannerStatus::kGoalInvalid:
            status = "goal_in_collision";
            detail = goals.size() == 1 && limits.contains(planner.request().goals.front())
                         ? describe(checker, checker.report(planner.request().goals.front()))
                         : "every goal configuration is in collision or outside the limits";
            break;
          default:
            status = mo::to_string(r.status);
            detail = "no path within the budget";
            break;
        }
      }
      out["status"] = status;
      if (!detail.empty()) {
        out["detail"] = detail;
      }
      if (opt->json) {
        std::printf("%s\n", out.dump().c_str());
      } else {
        std::printf("plan: %s%s%s\n", status.c_str(), detail.empty() ? "" : ": ", detail.c_str());
        if (status == "solved") {
          std::printf(
              "  %zu waypoints, %.3f rad, trajectory %.3f s, %.2f ms, %llu checks\n",
              out["waypoints"].size(), out["path_length_rad"].get<double>(),
              out["duration_s"].get<double>(), out["planning_time_ms"].get<double>(),
              static_cast<unsigned long long>(out["collision_checks"].get<std::uint64_t>()));
        }
      }
      exit_code = status == "solved" ? 0 : 1;
    } catch (const robot_cli::BadInput& e) {
      std::fprintf(stderr, "labmm plan: %s\n", e.what());
      if (opt->json) print_json_error("bad_input", e.what());
      exit_code = 2;
    }
  });
}

}  // namespace labmm::firmware
