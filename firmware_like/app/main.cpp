// labmm: one process that runs the mobile manipulator, its simulation and its tools.
// Each sub-command lives in firmware_like/commands/<name>_command.cpp.
#include <malloc.h>
#include <CLI/CLI.hpp>

#include <cstdio>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

#include "commands/commands.hpp"
#include "commands/json_error.hpp"

namespace {

// With --json anywhere on the command line, stdout holds exactly one JSON document, also when
// the arguments are refused before any command runs.
bool json_requested(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--json") == 0) return true;
  }
  return false;
}

// "--name=" with nothing after the '=' is an empty value; CLI11 2.1 would take the next argument
// as the value instead (`--q= --json` read "--json" as the angles). Splitting it into "--name" and
// "" makes both spellings of an empty value the same.
std::vector<std::string> split_empty_values(int argc, char** argv) {
  std::vector<std::string> args;
  bool positional = false;
  for (int i = 0; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--") positional = true;
    if (!positional && i > 0 && a.size() > 3 && a.rfind("--", 0) == 0 && a.back() == '=' &&
        a.find('=') == a.size() - 1) {
      a.pop_back();
      args.push_back(a);
      args.emplace_back();
      continue;
    }
    args.push_back(a);
  }
  return args;
}

}  // namespace

int main(int argc, char** argv) {
  // Perception's SIFT builds multi-megabyte pyramids inside OpenCV on every frame. With glibc's
  // defaults such blocks are mmapped and handed back to the kernel each time, which made a
  // detection up to 3x slower (docs/vision.md); keep them in the heap and never trim it.
  mallopt(M_MMAP_THRESHOLD, 64 * 1024 * 1024);
  mallopt(M_TRIM_THRESHOLD, 256 * 1024 * 1024);
  CLI::App app{"labmm: controller of a mobile manipulator in a self-driving chemistry lab"};
  app.require_subcommand(1);
  int exit_code = 0;
  namespace fw = labmm::firmware;
  fw::add_version_command(app, exit_code);
  fw::add_ur_emulator_command(app, exit_code);
  fw::add_fk_command(app, exit_code);
  fw::add_ik_command(app, exit_code);
  fw::add_workspace_command(app, exit_code);
  fw::add_exec_demo_command(app, exit_code);
  fw::add_gripper_command(app, exit_code);
  fw::add_detect_command(app, exit_code);
  fw::add_grasp_command(app, exit_code);
  fw::add_plan_command(app, exit_code);
  fw::add_campaign_command(app, exit_code);
  fw::add_run_command(app, exit_code);
  fw::add_sim_command(app, exit_code);

  std::vector<std::string> args = split_empty_values(argc, argv);
  std::vector<char*> arg_ptrs;
  for (std::string& a : args) arg_ptrs.push_back(a.data());
  try {
    app.parse(static_cast<int>(arg_ptrs.size()), arg_ptrs.data());
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    if (json_requested(argc, argv)) labmm::firmware::print_json_error("bad_input", e.what());
    return 2;  // bad input: CLI11 has named the argument
  } catch (const std::exception& e) {
    std::fprintf(stderr, "labmm: %s\n", e.what());
    if (json_requested(argc, argv)) labmm::firmware::print_json_error("internal", e.what());
    return 1;
  }
  return exit_code;
}
