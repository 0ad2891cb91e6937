#pragma once
// The emulator acting as labmm's external-control URScript: connects back to the PC's
// trajectory, script-command and reverse ports (5 attempts each, 0.2 s apart), then every
// controller cycle reads 32-byte commands with the per-message timeout, applies SERVOJ / SPEEDJ
// targets to the joint model, executes forwarded trajectories (TrajectoryExecutor), and on a
// read timeout logs "Socket timed out waiting for command on reverse_socket", calls stopj(4.0)
// and halts.
#include <array>
#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include "labmm/drivers/sim/ur_emulator/external_control_params.hpp"
#include "labmm/drivers/sim/ur_emulator/joint_model.hpp"
#include "labmm/drivers/sim/ur_emulator/stream_factory.hpp"
#include "labmm/drivers/sim/ur_emulator/trajectory_executor.hpp"
#include "labmm/drivers/ur/control_codec.hpp"

namespace labmm::drivers::sim {

// What the script-command interface (50004) has set in the controller.
struct ScriptCommandState {
  double payload_kg = 0.0;
  std::array<double, 3> payload_cog_m{};
  Joints tcp_offset{};  // x, y, z [m], rotation vector [rad]
  bool tool_contact_armed = false;
  bool force_mode = false;
};

class ExternalControlRunner {
 public:
  enum class State : std::uint8_t { kIdle, kConnecting, kRunning, kHalted };

  ExternalControlRunner(StreamFactory& factory, JointModel& model)
      : factory_(factory), model_(model) {}
  void start(const ExternalControlParams& p, std::int64_t now_ns);
  // `stop program`, a protective stop, power off: the program ends and its sockets close.
  void stop(std::string reason);
  // on_time false: a catch-up cycle of an emulator that woke late (standalone, wall clock); a
  // real controller never runs one, so it is not counted as a missed command.
  void step(std::int64_t now_ns, double dt_s, bool on_time = true);

  State state() const { return state_; }
  bool running() const { return state_ == State::kConnecting || state_ == State::kRunning; }
  std::uint64_t commands_received() const { return commands_; }
  // Streaming cycles (SERVOJ/SPEEDJ) that started on time and found no new command: the missed
  // cycles. catch_up_stale_cycles() counts those of late catch-up cycles separately.
  std::uint64_t stale_cycles() const { return stale_cycles_; }
  std::uint64_t streaming_cycles() const { return streaming_cycles_; }
  std::uint64_t catch_up_stale_cycles() const { return catch_up_stale_; }
  std::uint64_t timeouts() const { return timeouts_; }
  std::uint64_t ignored_setpoints() const { return ignored_; }
  std::uint64_t script_commands() const { return script_commands_; }
  std::uint64_t trajectories_done() const { return trajectories_done_; }
  // Why the program ended ("Socket timed out waiting for command on reverse_socket", ...).
  const std::string& halt_reason() const { return halt_reason_; }
  ur::control::ControlMode mode() const { return mode_; }
  const ScriptCommandState& script_state() const { return script_; }
  // Script commands the emulator takes without their effect (force mode, friction, gravity,
  // F/T input, tool voltage), for the log; drained by the caller.
  std::vector<std::string>& notes() { return notes_; }

 private:
  void connect_step(std::int64_t now_ns);
  bool read_reverse(std::int64_t now_ns);
  void read_trajectory();
  void read_script_commands();
  void apply(const ur::control::ScriptCommand& c);
  void tool_contact_step();
  void run_trajectory(double dt_s);
  void send_result(ur::control::TrajectoryResult r);
  void apply(const ur::control::ReverseMessage& m);
  void close_all();
  void halt(std::string reason);

  StreamFactory& factory_;
  JointModel& model_;
  ExternalControlParams params_;
  State state_ = State::kIdle;
  std::array<core::runtime::ConnectableStream*, 3> socks_{};  // trajectory, script command, reverse
  std::size_t connecting_ = 0;
  int attempts_ = 0;
  std::int64_t next_attempt_ns_ = 0;

  std::array<std::byte, ur::control::kScriptCommandBytes> rbuf_{};
  std::size_t rlen_ = 0;
  std::array<std::byte, ur::control::kTrajectoryPointBytes> tbuf_{};
  std::size_t tlen_ = 0;
  std::array<std::byte, ur::control::kScriptCommandBytes> cbuf_{};
  std::size_t clen_ = 0;

  bool got_first_ = false;
  std::int64_t deadline_ns_ = 0;  // 0: no deadline (blocking read)
  ur::control::ControlMode mode_ = ur::control::ControlMode::kIdle;
  Joints servo_q_{};
  Joints servo_qd_{};
  bool fresh_ = false;

  TrajectoryExecutor traj_;

  std::uint64_t commands_ = 0;
  std::uint64_t stale_cycles_ = 0;
  std::uint64_t catch_up_stale_ = 0;
  std::uint64_t streaming_cycles_ = 0;
  std::uint64_t timeouts_ = 0;
  std::uint64_t ignored_ = 0;
  std::uint64_t script_commands_ = 0;
  std::uint64_t trajectories_done_ = 0;
  std::string halt_reason_;
  ScriptCommandState script_;
  std::vector<std::string> notes_;
};

}  // namespace labmm::drivers::sim
