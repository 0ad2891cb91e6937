// `labmm run --config robot.yaml`: the mission on the robot. The configuration is read and
// checked completely first (config/robot_config); an error names the key and exits 2 before any
// device is opened. `--check` stops there and prints the resolved configuration.
#include <cstdio>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "commands/commands.hpp"
#include "config/robot_config.hpp"

namespace labmm::firmware {

void add_run_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("run", "Run the mission on the robot described by --config");
  struct Options {
    std::string config;
    bool check = false;
    bool json = false;
    double duration_s = 0.0;
  };
  auto opt = std::make_shared<Options>();
  cmd->add_option("--config", opt->config, "robot.yaml (docs/robot.yaml is an example)")
      ->required();
  cmd->add_flag("--check", opt->check, "Check the configuration, print it resolved, and stop");
  cmd->add_option("--duration", opt->duration_s, "Stop after this many seconds (0: the mission)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--json", opt->json, "One JSON document on stdout");
  cmd->callback([opt, &exit_code] {
    config::RobotConfig cfg;
    try {
      cfg = config::load_robot_config(opt->config);
    } catch (const config::ConfigError& e) {
      std::fprintf(stderr, "labmm run: %s\n", e.what());
      if (opt->json) {
        std::printf("%s\n",
                    nlohmann::json({{"ok", false},
                                    {"error", {{"kind", "configuration"}, {"message", e.what()}}}})
                        .dump()
                        .c_str());
      }
      exit_code = 2;
      return;
    }
    if (opt->check) {
      std::printf("%s\n", nlohmann::json({{"ok", true}, {"config", cfg.to_json()}}).dump().c_str());
      exit_code = 0;
      return;
    }
    std::fprintf(stderr, "labmm run: the mission system is not on this branch yet\n");
    exit_code = 1;
  });
}

}  // namespace labmm::firmware
