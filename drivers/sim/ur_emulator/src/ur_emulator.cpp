#include "labmm/drivers/sim/ur_emulator/ur_emulator.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "labmm/drivers/sim/ur_emulator/script_check.hpp"

namespace labmm::drivers::sim {

using core::runtime::ArmRobotMode;
using core::runtime::ArmSafetyMode;
using core::runtime::IoStatus;
using core::runtime::OpenStatus;

namespace {

ur::rtde::ControllerVersion version_of(ArmModel m) {
  return m == ArmModel::kUr5e ? ur::rtde::ControllerVersion{5, 15, 0, 121432}
                              : ur::rtde::ControllerVersion{3, 15, 8, 106339};
}

PrimaryIdentity identity_of(ArmModel m, const DhParameters& dh, const ArmLimits& lim) {
  PrimaryIdentity id;
  const auto v = version_of(m);
  id.version.project_name = "URControl";
  id.version.major = static_cast<std::uint8_t>(v.major);
  id.version.minor = static_cast<std::uint8_t>(v.minor);
  id.version.bugfix = static_cast<std::int32_t>(v.bugfix);
  id.version.build = static_cast<std::int32_t>(v.build);
  id.version.build_date = "01-01-2024, 00:00:00";
  auto& c = id.config;
  c.joint_min_rad = lim.q_min_rad;
  c.joint_max_rad = lim.q_max_rad;
  c.joint_vmax_rad_s = lim.qd_max_rad_s;
  c.joint_amax_rad_s2 = lim.qdd_max_rad_s2;
  c.v_joint_default = 1.05;
  c.a_joint_default = 1.4;
  c.v_tool_default = 0.25;
  c.a_tool_default = 1.2;
  c.eq_radius = 0.075;
  c.dh_a_m = dh.a_m;
  c.dh_d_m = dh.d_m;
  c.dh_alpha_rad = dh.alpha_rad;
  c.dh_theta_rad = dh.theta_rad;
  c.masterboard_version = 3;
  c.controller_box_type = m == ArmModel::kUr5e ? 3 : 2;
  c.robot_type = m == ArmModel::kUr5e ? 2 : 2;  // UR5 family
  c.robot_sub_type = 0;
  auto& k = id.kinematics;
  k.checksum = {0x1u, 0x2u, 0x3u, 0x4u, 0x5u, 0x6u};
  k.dh_theta_rad = dh.theta_rad;
  k.dh_a_m = dh.a_m;
  k.dh_d_m = dh.d_m;
  k.dh_alpha_rad = dh.alpha_rad;
  k.calibration_status = 2;  // linearised
  return id;
}

const char* mode_name(ArmRobotMode m) {
  switch (m) {
    case ArmRobotMode::kNoController:
      return "NO_CONTROLLER";
    case ArmRobotMode::kDisconnected:
      return "DISCONNECTED";
    case ArmRobotMode::kConfirmSafety:
      return "CONFIRM_SAFETY";
    case ArmRobotMode::kBooting:
      return "BOOTING";
    case ArmRobotMode::kPowerOff:
      return "POWER_OFF";
    case ArmRobotMode::kPowerOn:
      return "POWER_ON";
    case ArmRobotMode::kIdle:
      return "IDLE";
    case ArmRobotMode::kBackdrive:
      return "BACKDRIVE";
    case ArmRobotMode::kRunning:
      return "RUNNING";
  }
  return "UNKNOWN";
}

const char* safety_name(ArmSafetyMode s) {
  switch (s) {
    case ArmSafetyMode::kNormal:
      return "NORMAL";
    case ArmSafetyMode::kReduced:
      return "REDUCED";
    case ArmSafetyMode::kProtectiveStop:
      return "PROTECTIVE_STOP";
    case ArmSafetyMode::kRecovery:
      return "RECOVERY";
    case ArmSafetyMode::kSafeguardStop:
      return "SAFEGUARD_STOP";
    case ArmSafetyMode::kSystemEmergencyStop:
      return "SYSTEM_EMERGENCY_STOP";
    case ArmSafetyMode::kRobotEmergencyStop:
      return "ROBOT_EMERGENCY_STOP";
    case ArmSafetyMode::kViolation:
      return "VIOLATION";
    case ArmSafetyMode::kFault:
      return "FAULT";
  }
  return "UNKNOWN";
}

}  // namespace

UrEmulator::UrEmulator(UrEmulatorConfig config, UrEmulatorStreams streams, ArmPlant* plant)
    : config_(std::move(config)),
      streams_(streams),
      cycle_ns_(config_.model == ArmModel::kUr5e ? 2'000'000 : 8'000'000),
      model_(config_.model, plant),
      identity_(identity_of(config_.model, nominal_dh(config_.model), limits_of(config_.model))),
      runner_(streams.pc, model_) {
  const double idle_s = std::isfinite(config_.idle_timeout_s) ? config_.idle_timeout_s : 0.0;
  idle_limit_cycles_ =
      static_cast<std::uint64_t>(std::max(0.0, idle_s) * 1e9 / static_cast<double>(cycle_ns_));
  for (auto* s : streams.primary) {
    primary_.push_back(std::make_unique<PrimaryServer>(*s, *this, identity_));
  }
  for (auto* s : streams.secondary) {
    secondary_.push_back(std::make_unique<PrimaryServer>(*s, *this, identity_));
  }
  for (auto* s : streams.dashboard) {
    dashboard_.push_back(std::make_unique<DashboardServer>(*s, *this));
  }
  for (auto* s : streams.rtde) {
    rtde_.push_back(std::make_unique<RtdeServer>(*s, io_, version_of(config_.model),
                                                 config_.model == ArmModel::kUr5e ? 500.0 : 125.0,
                                                 rtde_owners_));
  }
  if (config_.start_running) {
    model_.power_on();
    model_.brake_release();
    for (int i = 0; i < 1000 && model_.robot_mode() != ArmRobotMode::kRunning; ++i) {
      model_.step(0.002);
    }
  }
  refresh_io();
}

UrEmulator::~UrEmulator() = default;

ur::primary::RobotModeData UrEmulator::mode_data() const {
  ur::primary::RobotModeData m;
  m.timestamp = static_cast<std::uint64_t>(io_.timestamp_s * 1e6);
  m.real_robot_connected = true;
  m.real_robot_enabled = true;
  m.power_on = model_.powered();
  m.estopped = model_.safety_mode() == ArmSafetyMode::kRobotEmergencyStop ||
               model_.safety_mode() == ArmSafetyMode::kSystemEmergencyStop;
  m.protective_stopped = model_.safety_mode() == ArmSafetyMode::kProtectiveStop;
  m.program_running = program_running_;
  m.program_paused = paused_;
  m.robot_mode = static_cast<std::int8_t>(model_.robot_mode());
  m.control_mode = 0;
  m.target_speed_fraction = io_.speed_slider_fraction;
  m.speed_scaling = io_.speed_scaling;
  m.target_speed_fraction_limit = 1.0;
  return m;
}

void UrEmulator::refresh_io() {
  io_.q_rad = model_.q();
  io_.qd_rad_s = model_.qd();
  io_.target_q_rad = model_.target_q();
  io_.target_qd_rad_s = model_.target_qd();
  const auto& sc = runner_.script_state();
  io_.tcp_offset = sc.tcp_offset;
  io_.payload_kg = sc.payload_kg;
  io_.payload_cog_m = sc.payload_cog_m;
  const Joints flange =
      config_.tcp_pose ? config_.tcp_pose(io_.q_rad) : flange_pose(config_.model, io_.q_rad);
  io_.tcp_pose = sc.tcp_offset == Joints{} ? flange : compose_pose(flange, sc.tcp_offset);
  for (auto& note : runner_.notes()) {
    log_.push_back(std::move(note));
  }
  runner_.notes().clear();
  io_.robot_mode = static_cast<std::int32_t>(model_.robot_mode());
  io_.safety_mode = static_cast<std::int32_t>(model_.safety_mode());
  io_.program_running = program_running_;
  io_.runtime_state = program_running_ ? (paused_ ? 3 : 2) : 1;
  io_.speed_scaling = model_.can_move() ? io_.speed_slider_fraction : 0.0;
}

void UrEmulator::step(std::int64_t now_ns) {
  if (next_ns_ < 0) {
    next_ns_ = now_ns;
  }
  while (next_ns_ <= now_ns) {
    // A cycle counts a missing command as a miss only if the previous state went out at least
    // half a period ago, so the driver had time to answer it. A late wake-up of the emulator
    // (wall clock on a loaded machine) and its catch-up cycles are the emulator's fault, not
    // the driver's; a real controller's cycle does not slip.
    const bool on_time = last_cycle_wall_ns_ < 0 || now_ns - last_cycle_wall_ns_ >= cycle_ns_ / 2;
    last_cycle_wall_ns_ = now_ns;
    cycle(next_ns_, on_time);
    next_ns_ += cycle_ns_;
  }
}

void UrEmulator::program_ended(const std::string& why) {
  if (!program_running_) {
    return;
  }
  program_running_ = false;
  paused_ = false;
  if (!why.empty()) {
    log_.push_back(why);
  }
  send_key("PROGRAM_XXX_STOPPED", program_name_);
}

void UrEmulator::send_key(std::string_view title, std::string_view text) {
  const auto ts = static_cast<std::uint64_t>(io_.timestamp_s * 1e6);
  for (auto& p : primary_) {
    p->send_key(ts, title, text);
  }
  for (auto& p : secondary_) {
    p->send_key(ts, title, text);
  }
}

void UrEmulator::send_runtime_exception(std::string_view text, std::uint32_t line,
                                        std::uint32_t column) {
  const auto ts = static_cast<std::uint64_t>(io_.timestamp_s * 1e6);
  for (auto& p : primary_) {
    p->send_runtime_exception(ts, text, line, column);
  }
  for (auto& p : secondary_) {
    p->send_runtime_exception(ts, text, line, column);
  }
}

void UrEmulator::cycle(std::int64_t t_ns, bool on_time) {
  now_ns_ = t_ns;
  const double dt = static_cast<double>(cycle_ns_) * 1e-9;
  ++io_.cycle;
  io_.timestamp_s = config_.boot_uptime_s + static_cast<double>(io_.cycle) * dt;
  const auto mode = mode_data();
  const std::uint64_t state_every = static_cast<std::uint64_t>(100'000'000 / cycle_ns_);  // 10 Hz
  const auto safety_before = model_.safety_mode();  // a script line may stop the arm below
  // Every session of a port runs each cycle; the free ones take new clients in order, and once
  // one free session found nobody waiting, the others do not ask again this cycle.
  bool accept = true;
  for (auto& d : dashboard_) {
    d->step(accept);
    accept = accept && d->connected();
  }
  close_idle(dashboard_);
  accept = true;
  for (auto& p : primary_) {
    p->step(io_.cycle, state_every, mode, accept);
    accept = accept && p->connected();
  }
  close_idle(primary_);
  accept = true;
  for (auto& p : secondary_) {
    p->step(io_.cycle, state_every, mode, accept);
    accept = accept && p->connected();
  }
  close_idle(secondary_);
  urcap_step();

  runner_.step(t_ns, dt, on_time);
  model_.step(dt);
  if (model_.safety_mode() != ArmSafetyMode::kNormal && safety_before == ArmSafetyMode::kNormal) {
    log_.push_back(std::string("safety: ") + safety_name(model_.safety_mode()));
    runner_.stop("protective stop");
  }
  if (program_running_ && !runner_.running() &&
      runner_.state() == ExternalControlRunner::State::kHalted) {
    program_ended(runner_.halt_reason());
  }
  refresh_io();
  accept = true;
  for (auto& r : rtde_) {
    r->step(accept);
    accept = accept && r->connected();
  }
  close_idle(rtde_);
}

template <typename Session>
void UrEmulator::close_idle(std::vector<std::unique_ptr<Session>>& sessions) {
  // Only a full port needs a slot back: then the session idle longest beyond the limit goes
  // (one per cycle), so idle clients cannot keep a real one out, and an idle client is never
  // disturbed while there is room.
  if (idle_limit_cycles_ == 0 || sessions.empty()) {
    return;
  }
  Session* idlest = nullptr;
  for (auto& s : sessions) {
    if (!s->connected()) {
      return;
    }
    if (idlest == nullptr || s->idle_cycles() > idlest->idle_cycles()) {
      idlest = s.get();
    }
  }
  if (idlest->idle_cycles() > idle_limit_cycles_) {
    log_.push_back("closed a client idle for " +
                   std::to_string(static_cast<double>(idlest->idle_cycles() * cycle_ns_) * 1e-9) +
                   " s on a full port");
    idlest->close();
  }
}

void UrEmulator::on_script_command(std::string_view line) {
  if (line == "power on") {
    model_.power_on();
  } else if (line == "power off") {
    runner_.stop("power off");
    model_.power_off();
  } else if (line == "set robotmode run") {
    model_.brake_release();
  } else if (line == "set unlock protective stop") {
    model_.unlock_protective_stop();
  } else if (line == "stop program") {
    runner_.stop("stop program");
    program_ended("");
  } else if (line == "protective_stop()") {
    // A one-line script runs as a program of that line: the arm stops as on a safety event.
    if (model_.can_move()) {
      model_.protective_stop();
    }
  } else {
    log_.push_back("ignored script line: " + std::string(line.substr(0, 80)));
  }
}

void UrEmulator::on_program(std::string name, std::string text) {
  if (program_running_) {
    runner_.stop("replaced by a new program");
    program_ended("");
  }
  if (const auto err = check_urscript(text)) {
    // As the controller: the program does not start, the error goes out on the primary port.
    log_.push_back("program " + name + " not started: " + err->text);
    send_runtime_exception(err->text, err->line, err->column);
    return;
  }
  if (!model_.can_move()) {
    const std::string why = "Program " + name + " not started: robot not running";
    log_.push_back(why);
    send_runtime_exception(why);
    return;
  }
  program_name_ = std::move(name);
  program_running_ = true;
  paused_ = false;
  send_key("PROGRAM_XXX_STARTED", program_name_);
  if (const auto p = parse_external_control(text)) {
    runner_.start(*p, now_ns_);
  } else {
    // A program the emulator cannot interpret: it "runs" for no time and ends.
    program_ended("program " + program_name_ + " is not labmm's external control; ended at once");
  }
}

void UrEmulator::urcap_step() {
  if (urcap_ == nullptr) {
    return;
  }
  const auto st = urcap_->open_step();
  if (st == OpenStatus::kInProgress) {
    return;
  }
  if (st != OpenStatus::kConnected) {
    log_.push_back("popup: URCap could not reach the script sender");
    urcap_ = nullptr;
    return;
  }
  if (!urcap_requested_) {
    const std::string_view req = "request_program\n";
    urcap_->write_some(ur::as_bytes(req));
    urcap_requested_ = true;
  }
  std::array<std::byte, 4096> buf{};
  while (urcap_ != nullptr) {
    const auto r = urcap_->read_some(buf);
    if (r.status == IoStatus::kOk) {
      urcap_assembler_->feed(std::string_view(reinterpret_cast<const char*>(buf.data()), r.bytes));
      continue;
    }
    if (r.status != IoStatus::kWouldBlock) {
      urcap_->close();
      urcap_ = nullptr;
    }
    break;
  }
  if (program_running_ && urcap_ != nullptr) {
    urcap_->close();  // the program arrived and started
    urcap_ = nullptr;
  }
}

std::string UrEmulator::on_dashboard(std::string_view cmd) {
  auto starts = [&](std::string_view p) { return cmd.substr(0, p.size()) == p; };
  if (cmd == "power on") {
    model_.power_on();
    return "Powering on";
  }
  if (cmd == "power off") {
    runner_.stop("power off");
    program_ended("");
    model_.power_off();
    return "Powering off";
  }
  if (cmd == "brake release") {
    model_.brake_release();
    return "Brake releasing";
  }
  if (cmd == "play") {
    if (!model_.can_move()) {
      return "Failed to execute: play";
    }
    if (config_.script_sender_port != 0) {
      urcap_ = streams_.pc.client(config_.script_sender_host, config_.script_sender_port);
      urcap_assembler_ = std::make_unique<ScriptAssembler>(*this);
      urcap_requested_ = false;
    } else {
      program_name_ = loaded_program_;
      program_running_ = true;
    }
    paused_ = false;
    return "Starting program";
  }
  if (cmd == "stop") {
    runner_.stop("stop");
    program_ended("");
    return "Stopped";
  }
  if (cmd == "pause") {
    if (program_running_) {
      paused_ = true;
    }
    return "Pausing program";
  }
  if (cmd == "unlock protective stop") {
    model_.unlock_protective_stop();
    return "Protective stop releasing";
  }
  if (cmd == "close safety popup") {
    return "closing safety popup";
  }
  if (cmd == "close popup") {
    return "closing popup";
  }
  if (cmd == "restart safety") {
    model_.release_emergency_stop();
    model_.unlock_protective_stop();
    return "Restarting safety";
  }
  if (starts("load installation ")) {
    installation_ = std::string(cmd.substr(18));
    return "Loading installation: " + installation_;
  }
  if (starts("load ")) {
    loaded_program_ = std::string(cmd.substr(5));
    return "Loading program: " + loaded_program_;
  }
  if (starts("popup ")) {
    log_.push_back("popup: " + std::string(cmd.substr(6)));
    return "showing popup";
  }
  if (starts("addToLog ")) {
    log_.push_back("log: " + std::string(cmd.substr(9)));
    return "Added log message";
  }
  if (cmd == "saveLog") {
    return "Log saved to disk";
  }
  if (cmd == "get operational mode") {
    return operational_mode_;
  }
  if (cmd == "set operational mode manual" || cmd == "set operational mode automatic") {
    operational_mode_ = cmd.back() == 'l' ? "MANUAL" : "AUTOMATIC";
    return "Operational mode " + operational_mode_ + " is set";
  }
  if (cmd == "clear operational mode") {
    operational_mode_ = "NONE";
    return "No longer controlling the operational mode. Current operational mode: NONE.";
  }
  if (starts("generate flight report")) {
    const auto type = cmd.size() > 23 ? std::string(cmd.substr(23)) : std::string("system");
    return "Generating flight report: " + type;
  }
  if (starts("generate support file ")) {
    return "Generating support file: " + std::string(cmd.substr(22));
  }
  if (cmd == "shutdown") {
    runner_.stop("shutdown");
    program_ended("");
    model_.power_off();
    return "Shutting down";
  }
  if (cmd == "get loaded program") {
    return "Loaded program: " + loaded_program_;
  }
  if (cmd == "running") {
    return program_running_ ? "Program running: true" : "Program running: false";
  }
  if (cmd == "programState") {
    // The controller names the program by its file name, not its path.
    const char* s = program_running_ ? (paused_ ? "PAUSED " : "PLAYING ") : "STOPPED ";
    const std::string& p = program_running_ ? program_name_ : loaded_program_;
    return s + p.substr(p.find_last_of('/') == std::string::npos ? 0 : p.find_last_of('/') + 1);
  }
  if (cmd == "robotmode") {
    return std::string("Robotmode: ") + mode_name(model_.robot_mode());
  }
  if (cmd == "safetymode") {
    return std::string("Safetymode: ") + safety_name(model_.safety_mode());
  }
  if (cmd == "safetystatus") {
    return std::string("Safetystatus: ") + safety_name(model_.safety_mode());
  }
  const auto v = version_of(config_.model);
  char version[64];
  std::snprintf(version, sizeof version, "%u.%u.%u.%u", v.major, v.minor, v.bugfix, v.build);
  if (cmd == "PolyscopeVersion") {
    return std::string("URSoftware ") + version + " (Jan 01 2024)";
  }
  if (cmd == "version") {
    return version;
  }
  if (cmd == "get robot model") {
    return "UR5";
  }
  if (cmd == "get serial number") {
    return "20205500001";
  }
  if (cmd == "is in remote control") {
    return "true";
  }
  if (cmd == "isProgramSaved") {
    return "true " + loaded_program_;
  }
  return "could not understand: '" + std::string(cmd) + "'";
}

}  // namespace labmm::drivers::sim
