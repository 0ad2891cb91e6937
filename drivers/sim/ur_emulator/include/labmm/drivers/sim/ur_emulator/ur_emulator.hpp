#pragma once
// The emulated UR controller: the robot side of RTDE (30004), primary (30001), secondary
// (30002) and dashboard (29999), and labmm's external-control program acting on a joint model.
// step(now_ns) runs every controller cycle due up to now (2 ms e-Series, 8 ms CB3), so it runs
// in lock-step in the simulation (in-memory streams) and in real time standalone (TCP).
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "labmm/core/runtime/hal/connectable_stream.hpp"
#include "labmm/drivers/sim/ur_emulator/controller_io.hpp"
#include "labmm/drivers/sim/ur_emulator/dashboard_server.hpp"
#include "labmm/drivers/sim/ur_emulator/external_control_runner.hpp"
#include "labmm/drivers/sim/ur_emulator/joint_model.hpp"
#include "labmm/drivers/sim/ur_emulator/nominal_kinematics.hpp"
#include "labmm/drivers/sim/ur_emulator/primary_server.hpp"
#include "labmm/drivers/sim/ur_emulator/rtde_server.hpp"
#include "labmm/drivers/sim/ur_emulator/script_sink.hpp"
#include "labmm/drivers/sim/ur_emulator/stream_factory.hpp"

namespace labmm::drivers::sim {

struct UrEmulatorConfig {
  ArmModel model = ArmModel::kUr5e;
  bool start_running = false;    // begin powered on with the brakes released
  double boot_uptime_s = 100.0;  // controller uptime at start (>= 40 s skips clients' boot checks)
  TcpPoseFunction tcp_pose;      // empty: core/robot's forward kinematics of the nominal model
  // URCap workflow: `play` asks the PC's script sender for the program.
  std::string script_sender_host;
  std::uint16_t script_sender_port = 0;
  // When every session of a robot port is taken, the client idle longest (neither sending nor
  // taking a byte) beyond this is closed to free its slot (0: never).
  double idle_timeout_s = 0.0;
};

// The streams of one robot port, one per client served at once (each an accepting slot).
using StreamSlots = std::span<core::runtime::ConnectableStream* const>;

struct UrEmulatorStreams {
  StreamSlots dashboard;
  StreamSlots primary;
  StreamSlots secondary;
  StreamSlots rtde;
  StreamFactory& pc;  // the sockets the URScript opens to the PC
};

class UrEmulator final : public ScriptSink, public DashboardHandler {
 public:
  UrEmulator(UrEmulatorConfig config, UrEmulatorStreams streams, ArmPlant* plant = nullptr);
  ~UrEmulator() override;

  // Runs every controller cycle with a start time <= now_ns.
  void step(std::int64_t now_ns);
  std::int64_t cycle_ns() const { return cycle_ns_; }

  JointModel& model() { return model_; }
  const ControllerIo& io() const { return io_; }
  ExternalControlRunner& runner() { return runner_; }
  // The first RTDE session (the one a single client gets).
  RtdeServer& rtde() { return *rtde_.front(); }
  std::uint64_t cycles() const { return io_.cycle; }
  // Popups and log lines the controller would show, oldest first.
  const std::vector<std::string>& log() const { return log_; }

  void on_script_command(std::string_view line) override;
  void on_program(std::string name, std::string text) override;
  std::string on_dashboard(std::string_view command) override;

 private:
  void cycle(std::int64_t t_ns, bool on_time);
  void refresh_io();
  void program_ended(const std::string& why);
  void urcap_step();
  void send_key(std::string_view title, std::string_view text);
  void send_runtime_exception(std::string_view text, std::uint32_t line = 0,
                              std::uint32_t column = 0);
  template <typename Session>
  void close_idle(std::vector<std::unique_ptr<Session>>& sessions);
  ur::primary::RobotModeData mode_data() const;

  UrEmulatorConfig config_;
  UrEmulatorStreams streams_;
  std::int64_t cycle_ns_;
  std::int64_t next_ns_ = -1;
  std::int64_t last_cycle_wall_ns_ = -1;
  std::int64_t now_ns_ = 0;
  std::uint64_t idle_limit_cycles_ = 0;
  JointModel model_;
  ControllerIo io_;
  PrimaryIdentity identity_;
  std::vector<std::unique_ptr<PrimaryServer>> primary_;
  std::vector<std::unique_ptr<PrimaryServer>> secondary_;
  std::vector<std::unique_ptr<DashboardServer>> dashboard_;
  RtdeInputOwners rtde_owners_;
  std::vector<std::unique_ptr<RtdeServer>> rtde_;
  ExternalControlRunner runner_;
  std::string program_name_;
  bool program_running_ = false;
  bool paused_ = false;
  std::string loaded_program_ = "<unnamed>";
  std::string installation_ = "default.installation";
  std::string operational_mode_ = "NONE";
  std::vector<std::string> log_;
  // URCap request in flight.
  core::runtime::ConnectableStream* urcap_ = nullptr;
  std::unique_ptr<ScriptAssembler> urcap_assembler_;
  bool urcap_requested_ = false;
};

}  // namespace labmm::drivers::sim
