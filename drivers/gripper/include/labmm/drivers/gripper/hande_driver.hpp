#pragma once
// The Hand-E driver: activation, moves in SI units, status polling and fault decoding, as a
// non-blocking state machine above a RegisterPort. step(now_ns) does a bounded amount of work:
// it collects the exchange in flight (if it has finished) and starts at most one new one, so the
// gripper task of the executive calls it every period and reads status(). The serial exchange
// itself happens off the cyclic path (ModbusRtuPort's I/O thread) or in-process (simulation).
//
// Every exchange has a timeout (the port's response timeout, and this driver's watchdog over a
// port that never completes); a timed-out or corrupted exchange is re-sent up to max_retries
// times and counted; then the gripper is reported as not answering and the command fails.
// No allocation after construction.
#include <cstdint>

#include "labmm/core/runtime/hal/register_port.hpp"
#include "labmm/core/runtime/messages/gripper_msgs.hpp"
#include "labmm/drivers/gripper/hande_config.hpp"
#include "labmm/drivers/gripper/hande_registers.hpp"

namespace labmm::drivers::gripper {

class HandeDriver {
 public:
  HandeDriver(core::runtime::RegisterPort& port, const HandeConfig& config);

  // Reset (rACT = 0), confirm, then a rising edge of rACT and wait for gSTA = 3. Also the
  // recovery from a major fault.
  void activate();
  // Go to an opening (0 closed .. stroke) at a speed and force. Returns false, changing nothing,
  // when an argument is outside the configured range.
  bool move(double opening_m, double speed_mps, double force_n);
  bool open(double speed_mps, double force_n) { return move(config_.stroke_m, speed_mps, force_n); }
  bool close(double speed_mps, double force_n) { return move(0.0, speed_mps, force_n); }
  bool apply(const core::runtime::GripperCommandMsg& command);

  void step(std::int64_t now_ns);

  const core::runtime::GripperStatusMsg& status() const { return status_; }
  // The last status registers read, decoded.
  const HandeStatus& registers() const { return raw_; }
  bool busy() const {
    return status_.command_result == core::runtime::GripperCommandResult::kPending;
  }
  const HandeConfig& config() const { return config_; }

 private:
  enum class Phase : std::uint8_t {
    kIdle,
    kResetWrite,     // write zeros (rACT = 0)
    kResetConfirm,   // poll until gACT = 0, gSTA = 0: the next rACT is a rising edge
    kActivateWrite,  // write rACT = 1
    kActivateWait,   // poll until gSTA = 3
    kMoveWrite,      // write rACT | rGTO with position, speed, force
    kMoveWait,       // poll until the echo matches and gOBJ != 0
  };

  void begin_command(Phase first);
  void start(const core::runtime::RegisterRequest& request, std::int64_t now_ns);
  void start_next(std::int64_t now_ns);
  void count(core::runtime::RegisterStatus status);
  void on_reply(const core::runtime::RegisterReply& reply, std::int64_t now_ns);
  void on_write_done(std::int64_t now_ns);
  void on_status(const HandeStatus& s, std::int64_t now_ns);
  void on_link_failure(std::int64_t now_ns);
  void check_deadline(std::int64_t now_ns);
  void finish(core::runtime::GripperCommandResult result, core::runtime::GripperError error);
  void derive_state();

  core::runtime::RegisterPort& port_;
  HandeConfig config_;

  Phase phase_ = Phase::kIdle;
  HandeCommand move_{};
  std::int64_t deadline_ns_ = 0;  // of the current wait phase

  core::runtime::RegisterRequest in_flight_{};
  std::uint32_t in_flight_seq_ = 0;  // command_seq when it was started: a newer command makes a
                                     // write in flight stale (its phase's write is sent anew)
  int attempts_ = 0;                 // re-sends of in_flight_ so far
  std::int64_t started_ns_ = 0;
  bool abandoned_ = false;  // the watchdog gave up on the exchange in flight
  std::int64_t next_poll_ns_ = 0;

  bool have_status_ = false;
  bool link_down_ = false;
  HandeStatus raw_{};
  core::runtime::GripperStatusMsg status_{};
};

}  // namespace labmm::drivers::gripper
