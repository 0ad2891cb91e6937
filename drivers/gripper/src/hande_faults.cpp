#include "labmm/drivers/gripper/hande_faults.hpp"

namespace labmm::drivers::gripper {

using core::runtime::GripperError;
using core::runtime::GripperObject;
using core::runtime::GripperRecovery;
using core::runtime::GripperState;

bool is_major_fault(std::uint8_t gflt) {
  return gflt >= 0x0A && gflt <= 0x0F;
}

const char* gflt_message(std::uint8_t gflt) {
  switch (gflt) {
    case kFaultNone:
      return "no fault";
    case kFaultActionDelayed:
      return "0x05 action delayed: the activation must complete before the action";
    case kFaultNotActivated:
      return "0x07 not activated: the activation bit (rACT) must be set before an action";
    case kFaultTemperature:
      return "0x08 maximum operating temperature exceeded: let the gripper cool down";
    case kFaultCommunication:
      return "0x09 no communication for at least 1 s";
    case kFaultUnderVoltage:
      return "0x0A under minimum operating voltage (major fault)";
    case kFaultAutoReleaseActive:
      return "0x0B automatic release in progress (major fault)";
    case kFaultInternal:
      return "0x0C internal processor fault (major fault)";
    case kFaultActivation:
      return "0x0D activation fault: check for an obstruction of the fingers (major fault)";
    case kFaultOvercurrent:
      return "0x0E overcurrent triggered (major fault)";
    case kFaultAutoReleaseDone:
      return "0x0F automatic release completed (major fault)";
    default:
      return "reserved fault code";
  }
}

const char* kflt_message(std::uint8_t kflt) {
  return kflt == 0 ? "no controller fault"
                   : "controller fault (kFLT, see the Robotiq controller manual for the code)";
}

GripperRecovery recovery_for(std::uint8_t gflt) {
  switch (gflt) {
    case kFaultNone:
      return GripperRecovery::kNone;
    case kFaultActionDelayed:
    case kFaultNotActivated:
      return GripperRecovery::kActivate;
    case kFaultTemperature:
      return GripperRecovery::kWait;
    case kFaultCommunication:
      return GripperRecovery::kResend;
    case kFaultUnderVoltage:
    case kFaultInternal:
      return GripperRecovery::kCheckHardware;
    default:
      // The other major faults (0x0B, 0x0D-0x0F) and the reserved codes: a rising edge of rACT
      // is the one reset the gripper documents.
      return GripperRecovery::kReactivate;
  }
}

const char* recovery_message(GripperRecovery r) {
  switch (r) {
    case GripperRecovery::kNone:
      return "none needed";
    case GripperRecovery::kActivate:
      return "activate the gripper, then repeat the command";
    case GripperRecovery::kWait:
      return "wait for the gripper to cool down, then repeat the command";
    case GripperRecovery::kResend:
      return "send the command again (the next valid command clears it)";
    case GripperRecovery::kReactivate:
      return "re-activate: reset (rACT = 0) then a rising edge of rACT";
    case GripperRecovery::kCheckHardware:
      return "re-activate (rising edge of rACT); if it recurs check the supply and wiring";
  }
  return "unknown";
}

const char* error_message(GripperError e) {
  switch (e) {
    case GripperError::kNone:
      return "no error";
    case GripperError::kNotActivated:
      return "the gripper is not activated: activate it first";
    case GripperError::kActivationTimeout:
      return "activation did not complete (gSTA never reached 3) within the activation timeout";
    case GripperError::kMotionTimeout:
      return "the fingers did not stop within the motion timeout";
    case GripperError::kNoAnswer:
      return "the gripper does not answer (timeouts, corrupted frames or device errors on every "
             "retry)";
    case GripperError::kException:
      return "the gripper rejected the request with a Modbus exception";
    case GripperError::kFault:
      return "the gripper reports a fault";
  }
  return "unknown error";
}

const char* error_name(GripperError e) {
  switch (e) {
    case GripperError::kNone:
      return "none";
    case GripperError::kNotActivated:
      return "not_activated";
    case GripperError::kActivationTimeout:
      return "activation_timeout";
    case GripperError::kMotionTimeout:
      return "motion_timeout";
    case GripperError::kNoAnswer:
      return "no_answer";
    case GripperError::kException:
      return "modbus_exception";
    case GripperError::kFault:
      return "fault";
  }
  return "unknown";
}

const char* state_name(GripperState s) {
  switch (s) {
    case GripperState::kUnknown:
      return "unknown";
    case GripperState::kInactive:
      return "inactive";
    case GripperState::kActivating:
      return "activating";
    case GripperState::kReady:
      return "ready";
    case GripperState::kMoving:
      return "moving";
    case GripperState::kFault:
      return "fault";
    case GripperState::kNoAnswer:
      return "no_answer";
  }
  return "unknown";
}

const char* object_name(GripperObject o) {
  switch (o) {
    case GripperObject::kMoving:
      return "moving";
    case GripperObject::kContactOpening:
      return "contact_opening";
    case GripperObject::kContactClosing:
      return "holding";
    case GripperObject::kAtRequest:
      return "at_request";
  }
  return "unknown";
}

}  // namespace labmm::drivers::gripper
