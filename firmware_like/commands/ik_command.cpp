// labmm ik --model ur5e --T "16 numbers" [--frame flange|tcp] [--near "q1 … q6"] [--aliases] --json
//   → {"solutions": [[6], …], "nearest": index or null, "status": "..."}
// Exit codes: 0 with solutions (singular statuses included), 1 unreachable (the JSON is still
// printed, status "unreachable", no solutions), 2 bad input.
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

#include "commands/commands.hpp"
#include "commands/json_error.hpp"
#include "commands/robot_cli.hpp"
#include "labmm/core/robot/branch_selection.hpp"
#include "labmm/core/robot/frames.hpp"
#include "labmm/core/robot/inverse_kinematics.hpp"

namespace labmm::firmware {

void add_ik_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("ik", "Inverse kinematics: every branch for a pose");
  struct Options {
    std::string model = "ur5e";
    std::string T;
    std::string frame = "flange";
    std::string near;
    bool aliases = false;
    bool json = false;
  };
  auto opt = std::make_shared<Options>();
  cmd->add_option("--model", opt->model, "Arm model: ur5e (default) or ur5");
  cmd->add_option("--T", opt->T, "Pose, 16 numbers row-major, in the DH base frame")->required();
  cmd->add_option("--frame", opt->frame, "Frame the pose is of: flange (default) or tcp");
  auto* near_option = cmd->add_option(
      "--near", opt->near,
      "Current joint angles: picks the nearest branch and θ6 at a wrist singularity");
  cmd->add_flag("--aliases", opt->aliases, "Add the ±2π variants within the joint limits");
  cmd->add_flag("--json", opt->json, "One JSON document on stdout");
  cmd->callback([opt, &exit_code, near_option] {
    namespace robot = core::robot;
    try {
      const robot::ArmModel model = robot_cli::parse_model(opt->model);
      const robot::Pose T_in = robot_cli::parse_pose(opt->T, "--T");
      const auto frame = robot::frame_by_name(opt->frame);
      if (!frame || (*frame != robot::Frame::kFlange && *frame != robot::Frame::kTcp)) {
        throw robot_cli::BadInput("--frame: unknown frame '" + opt->frame +
                                  "' (expected flange or tcp)");
      }
      const bool has_near = near_option->count() > 0;  // an empty --near is refused
      const robot::Joints near =
          has_near ? robot_cli::parse_joints(opt->near, "--near") : robot::Joints::Zero();
      const robot::Pose T = robot::flange_target_for(robot::ArmFrames{}, T_in, *frame);
      const robot::IkSolutions sol = robot::solve_ik(model, T, near[5]);

      std::vector<robot::Joints> list;
      for (int k = 0; k < sol.count; ++k) {
        const auto& q = sol.q[static_cast<std::size_t>(k)];
        if (!opt->aliases) {
          list.push_back(q);
          continue;
        }
        const robot::AliasSet set = robot::aliases_within_limits(model, q);
        for (int a = 0; a < set.count; ++a) list.push_back(set.q[static_cast<std::size_t>(a)]);
      }
      nlohmann::json nearest = nullptr;
      const robot::Joints w = robot::default_branch_weights();
      if (has_near && !list.empty() && !opt->aliases) {
        // Distance to each branch's nearest ±2π variant: q1 = π - ε is next to q1 = -π + ε.
        nearest = robot::nearest_branch(model, sol, near, w).index;
      } else if (has_near && !list.empty()) {
        std::size_t best = 0;
        for (std::size_t k = 1; k < list.size(); ++k) {
          if (robot::weighted_distance(list[k], near, w) <
              robot::weighted_distance(list[best], near, w)) {
            best = k;
          }
        }
        nearest = best;
      }
      nlohmann::json solutions = nlohmann::json::array();
      for (const auto& q : list) solutions.push_back(std::vector<double>(q.data(), q.data() + 6));
      const nlohmann::json out = {
          {"solutions", solutions}, {"nearest", nearest}, {"status", robot::to_string(sol.status)}};
      if (opt->json) {
        std::printf("%s\n", out.dump().c_str());
      } else {
        std::printf("status %s, %zu solutions\n", robot::to_string(sol.status), list.size());
        for (std::size_t k = 0; k < list.size(); ++k) {
          const auto& q = list[k];
          std::printf("%s[%zu] %10.6f %10.6f %10.6f %10.6f %10.6f %10.6f\n",
                      nearest.is_number() && nearest.get<std::size_t>() == k ? "*" : " ", k, q[0],
                      q[1], q[2], q[3], q[4], q[5]);
        }
      }
      exit_code = sol.count == 0 ? 1 : 0;
    } catch (const robot_cli::BadInput& e) {
      std::fprintf(stderr, "labmm ik: %s\n", e.what());
      if (opt->json) print_json_error("bad_input", e.what());
      exit_code = 2;
    }
  });
}

}  // namespace labmm::firmware
