#include <cstdio>

#include "commands/commands.hpp"

namespace labmm::firmware {

void add_version_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("version", "Print the labmm version");
  cmd->callback([&exit_code] {
    std::printf("labmm 0.1.0\n");
    exit_code = 0;
  });
}

}  // namespace labmm::firmware
