#pragma once
// The labmm sub-commands. Each add_*_command() registers one CLI11 sub-command; its callback
// stores the process exit code in `exit_code` (0 done, 1 the operation failed, 2 bad input or
// configuration; shared/ARCHITECTURE.md's conventions).
#include <CLI/CLI.hpp>

namespace labmm::firmware {

void add_version_command(CLI::App& app, int& exit_code);
void add_ur_emulator_command(CLI::App& app, int& exit_code);
void add_fk_command(CLI::App& app, int& exit_code);
void add_ik_command(CLI::App& app, int& exit_code);
void add_workspace_command(CLI::App& app, int& exit_code);
void add_exec_demo_command(CLI::App& app, int& exit_code);
void add_gripper_command(CLI::App& app, int& exit_code);
void add_detect_command(CLI::App& app, int& exit_code);
void add_grasp_command(CLI::App& app, int& exit_code);
void add_plan_command(CLI::App& app, int& exit_code);
void add_campaign_command(CLI::App& app, int& exit_code);
// `campaign submit`, registered by add_campaign_command on its sub-command.
void add_campaign_submit_command(CLI::App& campaign, int& exit_code);
void add_run_command(CLI::App& app, int& exit_code);
void add_sim_command(CLI::App& app, int& exit_code);

}  // namespace labmm::firmware
