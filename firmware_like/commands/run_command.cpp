// `labmm run --config robot.yaml`: the mission on the robot. The configuration is read and
// checked completely first (config/robot_config); an error names the key and exits 2 before any
// device is opened. `--check` stops there and prints the resolved configuration. Then the
// devices are brought up (run_backends: each must answer within robot.bring_up_timeout_s, the
// base last; one that does not exits 1 naming it, before anything moved), the MissionSystem
// is built on them and runs on the WallClockExecutive (one pinned thread per table core) until
// the mission ends, --duration passes, or SIGINT/SIGTERM (an operator abort: the mission stops
// the arm and ends as `aborted`). Progress on stderr; with --json one document on stdout.
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <memory>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "commands/commands.hpp"
#include "commands/option_checks.hpp"
#include "commands/run_backends.hpp"
#include "config/robot_config.hpp"
#include "labmm/core/runtime/latest_reader.hpp"
#include "labmm/drivers/linux/monotonic_clock.hpp"
#include "labmm/drivers/linux/wall_clock_executive.hpp"
#include "mission/mission_logic.hpp"
#include "wiring/mission_system.hpp"
#include "wiring/task_stats_report.hpp"

namespace labmm::firmware {

namespace {

namespace rt = core::runtime;
using nlohmann::json;

std::atomic<bool> g_abort{false};
void on_abort_signal(int) {
  g_abort = true;
}

// What the run saw at the moment the mission entered `close`: where the arm was, where it was
// told to grasp, and what the gripper was asked to do. The integration test checks these.
struct CloseSnapshot {
  bool seen = false;
  double t_s = 0.0;
  std::array<double, 6> q_rad{};
  std::array<double, 6> target_q_rad{};
  std::array<double, 6> tcp_pose{};
};

json simulated_base_json(const RunBackends::SimulatedBaseView& v) {
  return {{"started", v.started},
          {"frames_in", v.frames_in},
          {"max_abs_setpoint_rpm", v.max_abs_setpoint_rpm},
          {"any_enabled", v.any_enabled}};
}

}  // namespace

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
  cmd->add_option("--duration", opt->duration_s,
                  "Abort after this many seconds (0: the mission's own timeout)")
      ->check(option_checks::finite_in(0.0, 86400.0));
  cmd->add_flag("--json", opt->json, "One JSON document on stdout");
  cmd->callback([opt, &exit_code] {
    const auto fail = [&](const std::string& kind, const std::string& message, int code) {
      std::fprintf(stderr, "labmm run: %s\n", message.c_str());
      if (opt->json) {
        std::printf("%s\n", json({{"ok", false}, {"error", {{"kind", kind}, {"message", message}}}})
                                .dump()
                                .c_str());
      }
      exit_code = code;
    };
    config::RobotConfig cfg;
    try {
      cfg = config::load_robot_config(opt->config);
    } catch (const config::ConfigError& e) {
      fail("configuration", e.what(), 2);
      return;
    }
    if (opt->check) {
      std::printf("%s\n", json({{"ok", true}, {"config", cfg.to_json()}}).dump().c_str());
      exit_code = 0;
      return;
    }

    drivers::linux::MonotonicClock clock;
    std::unique_ptr<RunBackends> backends;
    try {
      backends = std::make_unique<RunBackends>(cfg, clock);
      backends->bring_up();  // every device answers, the base last, before anything moves
    } catch (const DeviceError& e) {
      const auto base = backends ? backends->simulated_base() : std::nullopt;
      if (opt->json && base) {  // what the simulated drives were told: nothing, here
        std::fprintf(stderr, "labmm run: %s\n", e.what());
        std::printf("%s\n", json({{"ok", false},
                                  {"error", {{"kind", "device"}, {"message", e.what()}}},
                                  {"simulated_base", simulated_base_json(*base)}})
                                .dump()
                                .c_str());
        exit_code = 1;
      } else {
        fail("device", e.what(), 1);
      }
      return;
    }
    MissionBackends mb = backends->mission_backends();
    mb.latency_clock = &clock;
    MissionOptions mo;
    mo.drive_base = cfg.mission.drive_base;
    mo.workstation_x_m = cfg.mission.workstation_x_m;
    mo.workstation_y_m = cfg.mission.workstation_y_m;
    mo.workstation_yaw_rad = cfg.mission.workstation_yaw_rad;
    mo.observe_target_m = cfg.mission.observe_target_m;
    mo.scene_base_x_m = cfg.mission.scene_base_x_m;
    mo.scene_base_y_m = cfg.mission.scene_base_y_m;
    mo.observe_stand_off_m = cfg.mission.observe_stand_off_m;
    mo.stand_off_m = cfg.mission.stand_off_m;
    mo.timeout_s = cfg.mission.timeout_s;
    // Two cores publish at once on hardware: the topic log hashes per topic (mission_system.hpp).
    MissionSystem system(mb, mo, rt::TopicLogMode::kPerTopic);
    drivers::linux::WallClockOptions wo;
    wo.cpu[0] = cfg.task_table.cpus[0];
    wo.cpu[1] = cfg.task_table.cpus[1];
    wo.fifo_priority = cfg.task_table.fifo_priority;
    wo.lock_memory = cfg.task_table.lock_memory;
    drivers::linux::WallClockExecutive exec(system.table(), system.tasks_by_id(), wo);

    g_abort = false;
    std::signal(SIGINT, on_abort_signal);
    std::signal(SIGTERM, on_abort_signal);
    std::fprintf(stderr, "labmm run: arm %s:%d (+%d), base %s, gripper %s, camera %s\n",
                 cfg.arm.host.c_str(), 30004, cfg.arm.port_offset, cfg.base.backend.c_str(),
                 cfg.gripper.backend.c_str(), cfg.camera.backend.c_str());
    exec.start();
    const auto t0 = std::chrono::steady_clock::now();
    // The monitor reads topics only (Latest is safe to read from any thread): never the tasks.
    rt::LatestReader<rt::MissionStatusMsg> status_reader(system.mission_status_topic());
    rt::LatestReader<rt::ArmStateMsg> arm_reader(system.arm_state_topic());
    CloseSnapshot close;
    rt::MissionStatusMsg status;
    rt::MissionState last_state = rt::MissionState::kNavigate;
    bool abort_sent = false;
    bool terminal = false;
    double abort_at_s = 0.0;
    double next_progress_s = 1.0;
    for (;;) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      const double t_s =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      status_reader.read(status);
      if (status.state != last_state) {
        std::fprintf(stderr, "labmm run: %7.2f s  %s (%s)\n", t_s, mission::to_string(status.state),
                     mission::to_string(status.reason));
        last_state = status.state;
      }
      if (t_s >= next_progress_s) {  // a heartbeat while a state lasts
        rt::ArmStateMsg arm;
        arm_reader.read(arm);
        std::fprintf(stderr,
                     "labmm run: %7.2f s  %s: object %.1f mm/s, arm q0..2 %.3f %.3f %.3f rad\n",
                     t_s, mission::to_string(status.state), 1e3 * status.object_speed_mps,
                     arm.q_rad[0], arm.q_rad[1], arm.q_rad[2]);
        next_progress_s = t_s + 1.0;
      }
      if (status.state == rt::MissionState::kClose && !close.seen) {
        rt::ArmStateMsg arm;
        arm_reader.read(arm);
        close.seen = true;
        close.t_s = t_s;
        close.q_rad = arm.q_rad;
        close.target_q_rad = arm.target_q_rad;
        close.tcp_pose = arm.tcp_pose;
      }
      if (status.state >= rt::MissionState::kSucceeded) {
        terminal = true;
        break;
      }
      if ((g_abort || (opt->duration_s > 0.0 && t_s > opt->duration_s)) && !abort_sent) {
        std::fprintf(stderr, "labmm run: abort requested\n");
        system.request_abort();
        abort_sent = true;
        abort_at_s = t_s;
      }
      if (abort_sent && t_s > abort_at_s + 5.0) break;  // the mission did not end by itself
    }
    // A few more frames, so the last commands reach the devices; then the simulated gripper's
    // registers say what it was told, over the real RTU link.
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    const auto gripper_view = backends->simulated_gripper();
    exec.stop();
    exec.join();
    std::signal(SIGINT, SIG_DFL);
    std::signal(SIGTERM, SIG_DFL);

    json events = json::array();
    for (const MissionEvent& e : system.events(exec.origin_ns())) {
      events.push_back({{"t_s", e.t_s}, {"state", e.state}, {"reason", e.reason}});
    }
    json j = {{"ok", true},
              {"outcome", terminal ? std::string(system.outcome()) : std::string("aborted")},
              {"hash", system.hash_hex()},
              {"wall_time_s",
               std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()},
              {"events", events}};
    if (close.seen) {
      j["close"] = {{"t_s", close.t_s},
                    {"q_rad", close.q_rad},
                    {"target_q_rad", close.target_q_rad},
                    {"tcp_pose", close.tcp_pose}};
    }
    if (const auto base = backends->simulated_base()) {
      j["simulated_base"] = simulated_base_json(*base);
    }
    if (gripper_view) {
      j["simulated_gripper"] = {{"activate", gripper_view->activate},
                                {"go_to", gripper_view->go_to},
                                {"position", gripper_view->position},
                                {"opening_m", gripper_view->opening_m}};
    }
    j["tasks"] = task_stats_json(system.table(), exec);
    print_task_stats(stderr, "labmm run", j["tasks"]);
    if (opt->json) std::printf("%s\n", j.dump().c_str());
    std::fprintf(stderr, "labmm run: outcome %s, hash %s\n",
                 j["outcome"].get<std::string>().c_str(), system.hash_hex().c_str());
    exit_code = 0;
  });
}

}  // namespace labmm::firmware
