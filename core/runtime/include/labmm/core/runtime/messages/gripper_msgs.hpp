#pragma once
// Gripper topic payloads (the Robotiq Hand-E). Trivially copyable; SI units in the names.
#include <cstdint>
#include <type_traits>

namespace labmm::core::runtime {

enum class GripperState : std::uint8_t {
  kUnknown,     // no status read yet
  kInactive,    // not activated (gSTA != 3): activate before moving
  kActivating,  // reset written, rACT set, waiting for gSTA = 3
  kReady,       // activated, fingers at rest
  kMoving,      // a move was written and the fingers have not stopped yet
  kFault,       // the gripper reports a fault (fault_gflt); see fault_recovery
  kNoAnswer,    // the gripper stopped answering (timeouts or corrupted frames after retries)
};

// gOBJ: why the fingers stopped.
enum class GripperObject : std::uint8_t {
  kMoving = 0,          // fingers moving towards the requested position
  kContactOpening = 1,  // stopped on contact while opening
  kContactClosing = 2,  // stopped on contact while closing: an object is held
  kAtRequest = 3,       // reached the requested position: nothing held
};

// What a fault needs before the gripper moves again.
enum class GripperRecovery : std::uint8_t {
  kNone,           // no fault
  kActivate,       // activate (rACT) first, then repeat the move (gFLT 0x05, 0x07)
  kWait,           // wait (cool down, automatic release finishing), then repeat (0x08, 0x0B)
  kResend,         // communication lapse: the next command clears it (0x09)
  kReactivate,     // major fault: a rising edge of rACT (reset, then activate) (0x0A-0x0F)
  kCheckHardware,  // reactivation did not help before: supply voltage, wiring (0x0A, 0x0C)
};

// The outcome of the last command (activate / move) the driver accepted.
enum class GripperCommandResult : std::uint8_t {
  kNone,     // no command yet
  kPending,  // in progress
  kDone,     // completed (a move: the fingers stopped; see object)
  kFailed,   // see error
};

enum class GripperError : std::uint8_t {
  kNone,
  kNotActivated,       // a move was asked of a gripper that is not activated
  kActivationTimeout,  // gSTA did not reach 3 within the activation timeout
  kMotionTimeout,      // the fingers did not stop within the motion timeout
  kNoAnswer,           // exchanges failed after every retry (timeouts, CRC errors)
  kException,          // the gripper answered with a Modbus exception (bad register/function)
  kFault,              // the gripper reported a fault (fault_gflt)
};

struct GripperStatusMsg {
  std::int64_t stamp_ns = 0;  // time of the status read this is decoded from
  GripperState state = GripperState::kUnknown;
  GripperObject object = GripperObject::kMoving;
  bool activated = false;            // gSTA == 3
  bool holding = false;              // object == kContactClosing
  double opening_m = 0.0;            // gPO as the distance between the fingers
  double requested_opening_m = 0.0;  // gPR echo
  double current_a = 0.0;            // gCU (about 10 mA per unit)
  std::uint8_t fault_gflt = 0;       // gripper fault (low nibble of status byte 2)
  std::uint8_t fault_kflt = 0;       // controller fault (high nibble of status byte 2)
  GripperRecovery recovery = GripperRecovery::kNone;
  std::uint32_t command_seq = 0;  // increments with every accepted command
  GripperCommandResult command_result = GripperCommandResult::kNone;
  GripperError error = GripperError::kNone;
  // Link statistics since start.
  std::uint32_t exchanges_ok = 0;
  std::uint32_t timeouts = 0;    // no answer within the response timeout (or the watchdog's)
  std::uint32_t crc_errors = 0;  // corrupted answers: bad CRC, or not matching the request
  std::uint32_t io_errors = 0;   // the device failed (unplugged, closed); the port reopens it
  std::uint32_t exceptions = 0;
  std::uint32_t retries = 0;
};

enum class GripperCommandKind : std::uint8_t { kNone, kActivate, kMove };

struct GripperCommandMsg {
  std::int64_t stamp_ns = 0;
  GripperCommandKind kind = GripperCommandKind::kNone;
  double opening_m = 0.0;  // 0 closed .. stroke open
  double speed_mps = 0.0;
  double force_n = 0.0;
};

static_assert(std::is_trivially_copyable_v<GripperStatusMsg>);
static_assert(std::is_trivially_copyable_v<GripperCommandMsg>);

}  // namespace labmm::core::runtime
