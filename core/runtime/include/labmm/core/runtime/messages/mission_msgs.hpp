#pragma once
// Topic payloads of the mission (firmware_like/tasks: arm, perception, planning, navigator and
// mission tasks). Trivially copyable, units in names. Poses are 16 numbers row-major (4×4,
// metres) in the arm's DH base frame unless the name says otherwise.
#include <array>
#include <cstdint>
#include <type_traits>

namespace labmm::core::runtime {

// The mission's states. The first group is the nominal sequence; the last nine are terminal and
// map one-to-one onto the outcomes of `labmm sim` (INTERFACES.md §3).
enum class MissionState : std::uint8_t {
  kNavigate,     // base drives to the workstation pose
  kSearch,       // arm at the observation posture, waiting for a detection
  kDetect,       // a detection: waiting for it to be confirmed over a few frames
  kTrack,        // tracking and following the object at a stand-off until it is still
  kChooseGrasp,  // grasp selection (sliced) for the still object
  kPlan,         // collision-checked motion plan to the pre-grasp posture (sliced)
  kApproach,     // along the plan, then straight in to the grasp pose
  kClose,        // gripper closing
  kLift,         // straight up by the lift height
  kVerify,       // holding: gripper reports an object for the hold time
  kRetreat,      // back to the observation posture with the object
  kLost,         // the object left the view while tracking: searching again (bounded)
  kSucceeded,
  kLostObject,
  kUnreachable,
  kPlanningFailed,
  kProtectiveStop,
  kAborted,
  kTimeout,
  kArmFault,   // the arm's driver lost the controller or its program: held, reason says which
  kBaseFault,  // the base stopped (e-stop, bus-off, stale feedback, link down, drive fault)
};
inline constexpr bool is_terminal(MissionState s) {
  return static_cast<std::uint8_t>(s) >= static_cast<std::uint8_t>(MissionState::kSucceeded);
}

// Why a state was entered (one per event).
enum class MissionReason : std::uint8_t {
  kStart,
  kArrived,             // the base reached the workstation pose
  kAtObservation,       // the arm reached the observation posture
  kObjectSeen,          // a detection with a pose
  kDetectionConfirmed,  // detected in enough consecutive frames
  kDetectionDropped,    // not confirmed: back to search
  kObjectStill,         // tracked and still for the still time
  kObjectMoved,         // moved again before the grasp was planned: follow again
  kGraspChosen,
  kNoFeasibleGrasp,
  kPlanSolved,
  kPlanFailed,
  kAtPreGrasp,
  kAtGrasp,
  kGripperHolding,
  kGripperEmpty,  // closed on nothing
  kLifted,
  kHeld,        // held for the hold time
  kDropped,     // the gripper stopped reporting the object
  kObjectLost,  // not seen for the loss time while tracking
  kReacquired,
  kLostTimeout,
  kProtectiveStop,
  kOperatorAbort,
  kTimeout,
  kRetreated,
  kArmFault,           // the arm task could not follow (IK unreachable on the way)
  kArmDisconnected,    // the arm driver lost a channel to the controller
  kArmProgramStopped,  // the controller's external-control program ended
  kBaseEstop,          // the base's e-stop latched
  kBaseBusOff,         // the CAN controller went bus-off
  kBaseStaleFeedback,  // a drive stopped answering
  kBaseLinkDown,       // the CAN interface went down
  kBaseDriveFault,     // a drive reported fault flags, or its configuration failed
};

struct MissionEventMsg {
  std::int64_t stamp_ns = 0;
  MissionState state = MissionState::kNavigate;     // entered
  MissionState previous = MissionState::kNavigate;  // left
  MissionReason reason = MissionReason::kStart;
};

// Published by the mission task every release.
struct MissionStatusMsg {
  std::int64_t stamp_ns = 0;
  MissionState state = MissionState::kNavigate;
  MissionReason reason = MissionReason::kStart;
  std::uint32_t events = 0;
  std::int64_t state_since_ns = 0;
  double object_speed_mps = 0.0;
  double lift_m = 0.0;  // how far the TCP has risen since the close (arm's own estimate)
  double held_s = 0.0;  // how long the gripper has reported the object since the lift
};

// What the arm task should do with the arm (written by the mission task).
enum class ArmCommandMode : std::uint8_t {
  kHold,       // hold the joints where they are
  kCartesian,  // move the flange to target_T_base_flange (straight line, speed-limited, IK
               // tracking with the nearest branch); for following, the target keeps moving
  kJointPath,  // follow the waypoints (joint space, speed-limited per joint), then hold the last
};

struct ArmCommandMsg {
  static constexpr std::size_t kMaxWaypoints = 32;
  std::int64_t stamp_ns = 0;
  std::uint32_t seq = 0;  // +1 for every new motion; the arm task reports the seq it finished
  ArmCommandMode mode = ArmCommandMode::kHold;
  std::uint8_t waypoint_count = 0;
  std::array<double, 16> T_base_flange{};
  double max_speed_mps = 0.10;
  double max_rot_rad_s = 0.6;
  double max_joint_speed_rad_s = 0.8;
  std::array<std::array<double, 6>, kMaxWaypoints> waypoints{};
};

// The arm task's progress on the current command.
struct ArmProgressMsg {
  std::int64_t stamp_ns = 0;
  std::uint32_t seq = 0;          // of the command being executed
  bool controlling = false;       // the driver streams setpoints to the controller
  bool reached = false;           // the setpoint is at the command's goal
  bool ik_failed = false;         // the last Cartesian step had no admissible IK solution
  std::uint32_t ik_failures = 0;  // since start
  std::array<double, 6> q_cmd_rad{};
  std::array<double, 16> T_base_flange{};  // FK of the actual joints
};

// The object in the arm's DH base frame (perception task, per processed camera frame).
struct ObjectInBaseMsg {
  std::int64_t stamp_ns = 0;  // the camera frame's stamp
  std::uint64_t frame_sequence = 0;
  bool detected = false;
  bool tracking = false;  // the tracker followed it from the previous frame
  std::array<double, 16> T_base_object{};
  std::array<double, 3> velocity_mps{};  // finite difference over the last frames
  double speed_mps = 0.0;
};

// A request to the planning task (grasp selection, then a motion plan).
enum class PlanningKind : std::uint8_t { kNone, kSelectGrasp, kPlanToJoints };

struct PlanningRequestMsg {
  std::int64_t stamp_ns = 0;
  std::uint32_t seq = 0;
  PlanningKind kind = PlanningKind::kNone;
  bool follow = false;  // grasp: keep the previous branch when close (hysteresis)
  std::array<double, 16> T_base_object{};
  std::array<double, 6> q_start_rad{};
  std::array<double, 6> q_goal_rad{};
};

enum class PlanningStatus : std::uint8_t { kIdle, kWorking, kDone, kFailed };

// The motion plan for the latest kPlanToJoints request.
struct PlanResultMsg {
  static constexpr std::size_t kMaxWaypoints = ArmCommandMsg::kMaxWaypoints;
  std::int64_t stamp_ns = 0;
  std::uint32_t seq = 0;  // of the request
  PlanningStatus status = PlanningStatus::kIdle;
  std::uint8_t planner_status = 0;  // planners::motion::PlannerStatus
  std::uint8_t waypoint_count = 0;
  std::uint32_t slices = 0;
  double length_rad = 0.0;
  std::array<std::array<double, 6>, kMaxWaypoints> waypoints{};
};

// The grasp task's answer, with the request it belongs to (GraspChoiceMsg carries the choice).
struct GraspResultMsg {
  std::int64_t stamp_ns = 0;
  std::uint32_t seq = 0;
  PlanningStatus status = PlanningStatus::kIdle;
  std::uint32_t slices = 0;
  std::array<double, 6> pre_grasp_q_rad{};  // IK of the pre-grasp pose nearest to the grasp
  bool pre_grasp_ok = false;
};

// The navigator's goal (mission task → navigator task).
struct BaseGoalMsg {
  std::int64_t stamp_ns = 0;
  bool active = false;  // false: stand still
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;
};

struct BaseNavStatusMsg {
  std::int64_t stamp_ns = 0;
  bool arrived = false;  // within tolerance and at rest
  double distance_m = 0.0;
  double yaw_error_rad = 0.0;
};

// Operator input: abort the mission, and the base's e-stop button and re-enable (the mission
// forwards both on base_safety, the base controller latches the e-stop until a re-enable).
struct OperatorMsg {
  std::int64_t stamp_ns = 0;
  bool abort = false;
  bool estop_pressed = false;
  std::uint32_t enable_requests = 0;  // +1 per re-enable request
};

static_assert(std::is_trivially_copyable_v<MissionEventMsg>);
static_assert(std::is_trivially_copyable_v<MissionStatusMsg>);
static_assert(std::is_trivially_copyable_v<ArmCommandMsg>);
static_assert(std::is_trivially_copyable_v<ArmProgressMsg>);
static_assert(std::is_trivially_copyable_v<ObjectInBaseMsg>);
static_assert(std::is_trivially_copyable_v<PlanningRequestMsg>);
static_assert(std::is_trivially_copyable_v<PlanResultMsg>);
static_assert(std::is_trivially_copyable_v<GraspResultMsg>);
static_assert(std::is_trivially_copyable_v<BaseGoalMsg>);
static_assert(std::is_trivially_copyable_v<BaseNavStatusMsg>);
static_assert(std::is_trivially_copyable_v<OperatorMsg>);

}  // namespace labmm::core::runtime
