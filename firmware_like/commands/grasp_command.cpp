// labmm grasp --object-pose "16 numbers" [--near "q1 … q6"] [--model ur5e] [--json] [family
// options]
//   → the chosen grasp: TCP, flange and pre-grasp poses (16 numbers, DH base frame), the joint
//     solution, its margins, the source's three angles (ψ, θ, φ) and the evaluations spent.
// The object frame is in the arm's DH base frame, its z axis the face normal. The scene is the
// one `labmm plan` plans in: --scene S.yaml, or the built-in lab scene; --no-scene: none. The
// fingers may touch the object's support (the table under it, reported as "support").
// Exit codes: 0 a grasp was chosen, 1 nothing feasible (status names why: unreachable,
// joint_limits, singular, collision; the JSON is still printed), 2 bad input (names the option).
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "commands/commands.hpp"
#include "commands/json_error.hpp"
#include "commands/option_checks.hpp"
#include "commands/robot_cli.hpp"
#include "config/scene_config.hpp"
#include "labmm/planners/collision/robot_link_frames.hpp"
#include "labmm/planners/grasp/grasp_selector.hpp"
#include "labmm/planners/grasp/scene_clearance.hpp"

namespace labmm::firmware {

namespace {
std::vector<double> joints_list(const core::robot::Joints& q) {
  return std::vector<double>(q.data(), q.data() + q.size());
}
}  // namespace

void add_grasp_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("grasp",
                                 "Choose a grasp for an object pose (NLopt, singularity-avoiding)");
  struct Options {
    std::string model = "ur5e";
    std::string object_pose;
    std::string near;
    std::string scene;
    double depth_m = 0.01;
    double opening_m = 0.05;
    double stand_off_m = 0.10;
    double tilt_tolerance_rad = 0.26;
    double yaw_period_rad = 3.14159265358979323846;
    double offset_range_m = 0.01;
    std::uint64_t seed = 1;
    bool no_scene = false;
    bool json = false;
  };
  auto opt = std::make_shared<Options>();
  cmd->add_option("--object-pose", opt->object_pose,
                  "Object frame, 16 numbers row-major, in the DH base frame (z: face normal)")
      ->required();
  auto* near_option = cmd->add_option(
      "--near", opt->near, "Current joint angles (rad): distance term and the nearest ±2π variant");
  cmd->add_option("--model", opt->model, "Arm model: ur5e (default) or ur5");
  // The validators refuse what CLI11 would otherwise take (NaN, and "" as 0); the callback
  // repeats the bounds with their reasons.
  namespace oc = option_checks;
  cmd->add_option("--depth", opt->depth_m, "TCP depth beyond the face along the approach (m)")
      ->check(oc::finite_in(-0.2, 0.2));
  cmd->add_option("--opening", opt->opening_m, "Finger opening before closing (m, 0..0.05)")
      ->check(oc::finite_in(0.0, 0.05));
  cmd->add_option("--stand-off", opt->stand_off_m, "Pre-grasp back-off along the approach (m)")
      ->check(oc::finite_in(0.0, 0.5));
  cmd->add_option("--tilt-tolerance", opt->tilt_tolerance_rad,
                  "Largest tilt of the approach from the normal (rad)")
      ->check(oc::finite_in(0.0, 1.5));
  cmd->add_option("--yaw-period", opt->yaw_period_rad,
                  "Symmetry period about the normal (rad; π for a two-jaw grasp, 2π for none)")
      ->check(oc::finite_above(0.0, 6.2832));
  cmd->add_option("--offset-range", opt->offset_range_m,
                  "Approach offset searched within ± this (m)")
      ->check(oc::finite_in(0.0, 0.1));
  cmd->add_option("--seed", opt->seed, "NLopt seed")->check(option_checks::whole_in(0, UINT64_MAX));
  cmd->add_option("--scene", opt->scene, "Scene YAML (default: the built-in lab scene)");
  cmd->add_flag("--no-scene", opt->no_scene, "No collision scene (reachability only)");
  cmd->add_flag("--json", opt->json, "One JSON document on stdout");
  cmd->callback([opt, &exit_code, near_option] {
    namespace robot = core::robot;
    namespace grasp = planners::grasp;
    namespace col = planners::collision;
    try {
      const robot::ArmModel model = robot_cli::parse_model(opt->model);
      const robot::Pose T_o = robot_cli::parse_pose(opt->object_pose, "--object-pose");
      const bool has_near = near_option->count() > 0;  // an empty --near is refused
      const robot::Joints near =
          has_near ? robot_cli::parse_joints(opt->near, "--near") : robot::Joints::Zero();
      if (!(opt->opening_m >= 0.0 && opt->opening_m <= 0.05)) {
        throw robot_cli::BadInput("--opening: must be within 0..0.05 m (Hand-E stroke)");
      }
      if (!(opt->tilt_tolerance_rad >= 0.0 && opt->tilt_tolerance_rad < 1.5)) {
        throw robot_cli::BadInput("--tilt-tolerance: must be within 0..1.5 rad");
      }
      if (!(opt->yaw_period_rad > 0.0 && opt->yaw_period_rad <= 6.2832)) {
        throw robot_cli::BadInput("--yaw-period: must be within (0, 2π] rad");
      }
      if (!(opt->offset_range_m >= 0.0 && opt->offset_range_m <= 0.1)) {
        throw robot_cli::BadInput("--offset-range: must be within 0..0.1 m");
      }
      if (!(opt->stand_off_m >= 0.0 && opt->stand_off_m <= 0.5)) {
        throw robot_cli::BadInput("--stand-off: must be within 0..0.5 m");
      }
      if (!(std::abs(opt->depth_m) <= 0.2)) {
        throw robot_cli::BadInput("--depth: must be within ±0.2 m");
      }
      grasp::GraspFamily family =
          grasp::define_grasp(opt->depth_m, opt->opening_m, opt->stand_off_m);
      family.tilt_tolerance_rad = opt->tilt_tolerance_rad;
      family.yaw_period_rad = opt->yaw_period_rad;
      family.offset_min_m = -opt->offset_range_m;
      family.offset_max_m = opt->offset_range_m;

      if (opt->no_scene && !opt->scene.empty()) {
        throw robot_cli::BadInput("--scene: cannot be combined with --no-scene");
      }
      col::Scene scene;
      try {
        scene = opt->scene.empty() ? col::default_lab_scene() : config::load_scene_file(opt->scene);
      } catch (const config::SceneError& e) {
        throw robot_cli::BadInput(e.what());
      }
      if (opt->no_scene) scene.objects.clear();

      const robot::ArmFrames frames;
      col::ToolGeometry tool;
      tool.gripper_opening_m = family.opening_m;  // the fingers as they approach
      const col::RobotLinkFrames link_frames(model);
      grasp::SceneClearance clearance(scene, col::ArmCapsuleModel::for_arm(model, tool),
                                      link_frames);
      grasp::SelectorConfig cfg;
      cfg.seed = opt->seed;
      grasp::GraspSelector selector(model, frames, opt->no_scene ? nullptr : &clearance, cfg);
      grasp::GraspRequest req;
      req.T_base_object = T_o;
      req.families = &family;
      req.family_count = 1;
      req.q_current_rad = has_near ? &near : nullptr;
      const grasp::GraspChoice c = selector.select(req);

      const int support = clearance.support_object();
      nlohmann::json out = {
          {"status", c.ok() ? "ok" : "infeasible"},
          {"reason", c.ok() ? nullptr : nlohmann::json(grasp::to_string(c.status))},
          {"evaluations", c.evaluations},
          {"scene", opt->no_scene ? nlohmann::json(nullptr) : nlohmann::json(scene.name)},
          {"support", support >= 0 ? nlohmann::json(clearance.object_name(support))
                                   : nlohmann::json(nullptr)}};
      // The selector's clearance is bounded (reach_m); report the exact one and what it is to.
      double exact_clearance = 0.0;
      nlohmann::json nearest = nullptr;
      if (c.ok() && !opt->no_scene) {
        exact_clearance = clearance.exact_clearance_m(c.score.q_rad);
        const grasp::ClearanceWitness& w = clearance.witness();
        if (w.capsule >= 0) {
          nearest = {{"capsule", std::string(clearance.arm().capsule(w.capsule).name)}};
          if (w.object >= 0) nearest["object"] = clearance.object_name(w.object);
          if (w.other_capsule >= 0) {
            nearest["other_capsule"] = std::string(clearance.arm().capsule(w.other_capsule).name);
          }
        }
      }
      if (c.ok()) {
        const auto& m = c.score.margins;
        out["T_tcp"] = robot_cli::pose_to_row_major(c.T_base_tcp);
        out["T_flange"] = robot_cli::pose_to_row_major(c.T_base_flange);
        out["T_pre_grasp"] = robot_cli::pose_to_row_major(c.T_base_pre_grasp);
        out["q_rad"] = joints_list(c.score.q_rad);
        out["branch"] = c.branch;
        out["params"] = {{"yaw_rad", c.params.yaw_rad},
                         {"offset_m", c.params.offset_m},
                         {"tilt_x_rad", c.params.tilt_x_rad},
                         {"tilt_y_rad", c.params.tilt_y_rad}};
        out["margins"] = {{"manipulability", c.score.manipulability},
                          {"elbow_sin", m.elbow_sin},
                          {"wrist_sin", m.wrist_sin},
                          {"shoulder_m", m.shoulder_m},
                          {"min_normalised", m.min_normalised},
                          {"joint_limit_rad", c.score.joint_limit_margin_rad},
                          {"clearance_m", opt->no_scene ? nlohmann::json(nullptr)
                                                        : nlohmann::json(exact_clearance)},
                          {"distance_rad", c.score.distance_rad}};
        out["angles"] = {{"psi_rad", c.angles.psi_rad},
                         {"theta_rad", c.angles.theta_rad},
                         {"phi_rad", c.angles.phi_rad}};
        out["clearance_nearest"] = nearest;
        out["objective"] = c.score.objective;
        out["opening_m"] = family.opening_m;
      }
      if (opt->json) {
        std::printf("%s\n", out.dump().c_str());
      } else if (c.ok()) {
        const auto& q = c.score.q_rad;
        std::printf(
            "grasp ok: branch %d, manipulability %.5f, min factor %.3f, clearance %.3f m, %d "
            "evaluations\n",
            c.branch, c.score.manipulability, c.score.margins.min_normalised, exact_clearance,
            c.evaluations);
        std::printf("q   %10.6f %10.6f %10.6f %10.6f %10.6f %10.6f\n", q[0], q[1], q[2], q[3], q[4],
                    q[5]);
        std::printf("psi %.6f theta %.6f phi %.6f\n", c.angles.psi_rad, c.angles.theta_rad,
                    c.angles.phi_rad);
      } else {
        std::printf("no feasible grasp: %s (%d evaluations)\n", grasp::to_string(c.status),
                    c.evaluations);
      }
      exit_code = c.ok() ? 0 : 1;
    } catch (const robot_cli::BadInput& e) {
      std::fprintf(stderr, "labmm grasp: %s\n", e.what());
      if (opt->json) print_json_error("bad_input", e.what());
      exit_code = 2;
    }
  });
}

}  // namespace labmm::firmware
