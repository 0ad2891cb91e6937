// `labmm gripper`: bench tool for the Robotiq Hand-E. It runs the same driver as the gripper task
// (HandeDriver over ModbusRtuPort, libmodbus RTU) on a serial device, or with --simulated on the
// simulated Hand-E behind a pseudo-terminal, so it can be tried without hardware.
//
//   labmm gripper --device /dev/ttyUSB0 activate --json
//   labmm gripper --device /dev/ttyUSB0 close --force 80 --json
//   labmm gripper --simulated --object-width-m 0.03 close --activate --json
//
// Exit codes: 0 done (a close on nothing is done: "holding": false); 1 the operation failed (the
// gripper does not answer, reports a fault, is not activated, or an activation / motion timed
// out: "error.kind" says which); 2 bad input or configuration (an argument out of range, a
// device that cannot be opened). SIGINT/SIGTERM stop waiting: the status as it is then, with
// "error.kind": "interrupted", then the process ends by that signal.
#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <thread>

#include "commands/commands.hpp"
#include "commands/interrupt_scope.hpp"
#include "commands/option_checks.hpp"
#include "labmm/drivers/gripper/hande_driver.hpp"
#include "labmm/drivers/gripper/hande_faults.hpp"
#include "labmm/drivers/gripper/modbus_rtu_port.hpp"
#include "labmm/drivers/linux/pty_pair.hpp"
#include "labmm/drivers/sim/hande/hande_server_thread.hpp"

namespace labmm::firmware {
namespace {

namespace g = drivers::gripper;
namespace rt = core::runtime;

struct GripperCli {
  std::string device = "/dev/ttyUSB0";
  bool simulated = false;
  double object_width_m = 0.0;
  int slave = 9;
  int timeout_ms = 50;
  bool json = false;
  double speed_mps = 0.100;
  double force_n = 60.0;
  bool activate_first = false;
};

nlohmann::json status_json(const rt::GripperStatusMsg& s) {
  return {
      {"state", g::state_name(s.state)},
      {"activated", s.activated},
      // gOBJ = 0 means "moving" only while a go-to is under way.
      {"object", s.object == rt::GripperObject::kMoving && s.state != rt::GripperState::kMoving
                     ? "none"
                     : g::object_name(s.object)},
      {"holding", s.holding},
      {"opening_m", s.opening_m},
      {"requested_opening_m", s.requested_opening_m},
      {"current_a", s.current_a},
      {"fault",
       {{"gflt", s.fault_gflt},
        {"kflt", s.fault_kflt},
        {"message", g::gflt_message(s.fault_gflt)},
        {"controller", g::kflt_message(s.fault_kflt)},
        {"recovery", g::recovery_message(s.recovery)}}},
      {"link",
       {{"exchanges_ok", s.exchanges_ok},
        {"timeouts", s.timeouts},
        {"crc_errors", s.crc_errors},
        {"io_errors", s.io_errors},
        {"exceptions", s.exceptions},
        {"retries", s.retries}}},
  };
}

int fail_config(const GripperCli& o, const std::string& message) {
  if (o.json) {
    std::printf("%s\n", nlohmann::json{{"ok", false},
                                       {"error", {{"kind", "configuration"}, {"message", message}}}}
                            .dump()
                            .c_str());
  }
  std::fprintf(stderr, "labmm gripper: %s\n", message.c_str());
  return 2;
}

// Runs the driver on the wall clock at 1 kHz until `done` says so or the deadline passes.
template <class Done>
void run_until(g::HandeDriver& driver, std::chrono::steady_clock::time_point t0, double max_s,
               Done done) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(max_s);
  while (std::chrono::steady_clock::now() < deadline && !InterruptScope::requested()) {
    driver.step(
        std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - t0)
            .count());
    if (done()) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

int run(const GripperCli& o, const std::string& action) {
  g::HandeConfig cfg;
  cfg.device = o.device;
  cfg.slave_id = static_cast<std::uint8_t>(o.slave);
  cfg.response_timeout_ns = static_cast<std::int64_t>(o.timeout_ms) * 1'000'000;
  cfg.poll_period_ns = 20'000'000;  // a bench tool may poll faster than the 10 Hz task

  std::unique_ptr<drivers::linux::PtyPair> pty;
  std::unique_ptr<drivers::sim::HandeServerThread> sim;
  std::string error;
  if (o.simulated) {
    pty = drivers::linux::PtyPair::open(error);
    if (!pty) return fail_config(o, "--simulated: " + error);
    drivers::sim::SimulatedHandeConfig sc;
    sim = std::make_unique<drivers::sim::HandeServerThread>(*pty, sc, cfg.slave_id);
    sim->with([&](drivers::sim::SimulatedHande& h, auto&, auto&) {
      h.set_object_width_m(o.object_width_m);
    });
    cfg.device = pty->slave_path();
  }
  auto port = g::ModbusRtuPort::open(cfg, error);
  if (!port) return fail_config(o, "--device: " + error);
  g::HandeDriver driver(*port, cfg);
  const auto t0 = std::chrono::steady_clock::now();
  const InterruptScope interrupt;
  std::fprintf(stderr, "labmm gripper: %s on %s (SIGINT stops)\n", action.c_str(),
               o.simulated ? "the simulated Hand-E" : o.device.c_str());
  const double link_s = 1.0 + 4.0 * static_cast<double>(o.timeout_ms) / 1000.0;

  // Every action starts from a status read: the answer to `status`, and what open / close need
  // to know (activated or not).
  run_until(driver, t0, link_s, [&] {
    const auto& s = driver.status();
    return s.exchanges_ok > 0 || s.state == rt::GripperState::kNoAnswer;
  });
  bool ok = driver.status().exchanges_ok > 0;
  rt::GripperError err = ok ? rt::GripperError::kNone : rt::GripperError::kNoAnswer;
  auto run_command = [&](double max_s) {
    run_until(driver, t0, max_s, [&] { return !driver.busy(); });
    const auto& s = driver.status();
    ok = s.command_result == rt::GripperCommandResult::kDone;
    err = ok ? rt::GripperError::kNone
             : (s.command_result == rt::GripperCommandResult::kPending ? rt::GripperError::kNoAnswer
                                                                       : s.error);
  };
  const double activation_s = static_cast<double>(cfg.activation_timeout_ns) * 1e-9 + link_s;
  if (InterruptScope::requested()) ok = false;  // nothing more is sent to the gripper
  if (ok && (action == "activate" || (o.activate_first && !driver.status().activated))) {
    std::fprintf(stderr, "labmm gripper: activating\n");
    driver.activate();
    run_command(activation_s);
  }
  if (ok && !InterruptScope::requested() && (action == "open" || action == "close")) {
    const double target = action == "open" ? cfg.stroke_m : 0.0;
    if (!driver.move(target, o.speed_mps, o.force_n)) {
      return fail_config(o, "--speed or --force outside the configured range");
    }
    std::fprintf(stderr, "labmm gripper: %s at %.3f m/s, %.0f N\n", action.c_str(), o.speed_mps,
                 o.force_n);
    const double motion_s = cfg.stroke_m / o.speed_mps +
                            static_cast<double>(cfg.motion_timeout_margin_ns) * 1e-9 + link_s;
    run_command(motion_s);
  }

  const bool interrupted = InterruptScope::requested();
  if (interrupted) ok = false;
  const std::string error_kind = interrupted ? std::string("interrupted") : g::error_name(err);
  const std::string error_message =
      interrupted ? "interrupted by signal " + std::to_string(InterruptScope::signal_number())
                  : std::string(g::error_message(err));
  const auto& s = driver.status();
  if (o.json) {
    nlohmann::json out{{"command", action},
                       {"ok", ok},
                       {"device", o.simulated ? std::string("simulated") : o.device},
                       {"status", status_json(s)}};
    out["error"] = ok ? nlohmann::json(nullptr)
                      : nlohmann::json{{"kind", error_kind}, {"message", error_message}};
    out["interrupted"] = interrupted;
    std::printf("%s\n", out.dump().c_str());
  } else {
    std::printf("%s: %s, state %s, opening %.4f m, %s, current %.2f A\n", action.c_str(),
                ok ? "done" : "FAILED", g::state_name(s.state), s.opening_m,
                s.holding ? "holding an object" : "nothing held", s.current_a);
    if (s.fault_gflt != 0) {
      std::printf("fault %s; recovery: %s\n", g::gflt_message(s.fault_gflt),
                  g::recovery_message(s.recovery));
    }
  }
  if (!ok) std::fprintf(stderr, "labmm gripper: %s\n", error_message.c_str());
  if (interrupted) InterruptScope::end_by_signal();
  return ok ? 0 : 1;
}

}  // namespace

void add_gripper_command(CLI::App& app, int& exit_code) {
  auto opts = std::make_shared<GripperCli>();
  auto* cmd = app.add_subcommand("gripper",
                                 "Robotiq Hand-E over Modbus RTU: activate, open, "
                                 "close, status (exit 0 done, 1 failed, 2 bad input)");
  cmd->require_subcommand(1);
  cmd->add_option("--device", opts->device, "Serial device of the gripper (RS-485 adapter)")
      ->capture_default_str();
  cmd->add_flag("--simulated", opts->simulated,
                "Use the simulated Hand-E behind a pseudo-terminal instead of --device");
  cmd->add_option("--object-width-m", opts->object_width_m,
                  "With --simulated: width of an object between the fingers (0: none)")
      ->check(option_checks::finite_in(0.0, 0.05));
  cmd->add_option("--slave", opts->slave, "Modbus slave id")
      ->check(option_checks::whole_in(1, 247))
      ->capture_default_str();
  cmd->add_option("--timeout-ms", opts->timeout_ms, "Response timeout of one exchange")
      ->check(option_checks::whole_in(5, 5000))
      ->capture_default_str();
  cmd->add_flag("--json", opts->json, "One JSON document on standard output");

  auto add_action = [&](const char* name, const char* help) {
    auto* sub = cmd->add_subcommand(name, help);
    sub->fallthrough();  // gripper options (--json, --device) may follow the action
    sub->callback(
        [opts, &exit_code, action = std::string(name)] { exit_code = run(*opts, action); });
    return sub;
  };
  add_action("activate", "Reset, then activate (rising edge of rACT); wait for gSTA = 3");
  add_action("status", "Read and decode the status registers");
  for (const char* name : {"open", "close"}) {
    auto* sub = add_action(name, name[0] == 'o' ? "Open fully" : "Close until contact or closed");
    sub->add_option("--speed", opts->speed_mps, "Finger speed, m/s")
        ->check(option_checks::finite_in(0.020, 0.150))
        ->capture_default_str();
    sub->add_option("--force", opts->force_n, "Grip force, N")
        ->check(option_checks::finite_in(20.0, 185.0))
        ->capture_default_str();
    sub->add_flag("--activate", opts->activate_first, "Activate first if not activated");
  }
}

}  // namespace labmm::firmware
