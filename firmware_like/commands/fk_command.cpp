// labmm fk --model ur5e --q "q1 … q6" [--frame flange|tcp|camera] --json → {"T": [16 numbers]}
// The pose of the frame in the arm's DH base frame.
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

#include "commands/commands.hpp"
#include "commands/json_error.hpp"
#include "commands/robot_cli.hpp"
#include "labmm/core/robot/frames.hpp"

namespace labmm::firmware {

void add_fk_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("fk", "Forward kinematics: pose of a frame in the DH base frame");
  struct Options {
    std::string model = "ur5e";
    std::string q;
    std::string frame = "flange";
    bool json = false;
  };
  auto opt = std::make_shared<Options>();
  cmd->add_option("--model", opt->model, "Arm model: ur5e (default) or ur5");
  cmd->add_option("--q", opt->q, "Six joint angles (rad), e.g. \"0 -1.57 0 -1.57 0 0\"")
      ->required();
  cmd->add_option("--frame", opt->frame, "flange (default), tcp or camera");
  cmd->add_flag("--json", opt->json, "One JSON document on stdout");
  cmd->callback([opt, &exit_code] {
    namespace robot = core::robot;
    try {
      const robot::ArmModel model = robot_cli::parse_model(opt->model);
      const robot::Joints q = robot_cli::parse_joints(opt->q, "--q");
      const auto frame = robot::frame_by_name(opt->frame);
      if (!frame || (*frame != robot::Frame::kFlange && *frame != robot::Frame::kTcp &&
                     *frame != robot::Frame::kCamera)) {
        throw robot_cli::BadInput("--frame: unknown frame '" + opt->frame +
                                  "' (expected flange, tcp or camera)");
      }
      const robot::Pose T = robot::fk_frame(model, robot::ArmFrames{}, q, *frame);
      const auto v = robot_cli::pose_to_row_major(T);
      if (opt->json) {
        std::printf("%s\n", nlohmann::json{{"T", v}}.dump().c_str());
      } else {
        for (int r = 0; r < 4; ++r) {
          std::printf("%12.9f %12.9f %12.9f %12.9f\n", v[static_cast<std::size_t>(4 * r)],
                      v[static_cast<std::size_t>(4 * r + 1)],
                      v[static_cast<std::size_t>(4 * r + 2)],
                      v[static_cast<std::size_t>(4 * r + 3)]);
        }
      }
      exit_code = 0;
    } catch (const robot_cli::BadInput& e) {
      std::fprintf(stderr, "labmm fk: %s\n", e.what());
      if (opt->json) print_json_error("bad_input", e.what());
      exit_code = 2;
    }
  });
}

}  // namespace labmm::firmware
