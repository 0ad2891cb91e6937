#include "wiring/mission_system.hpp"

#include <cmath>
#include <stdexcept>

#include "labmm/core/robot/branch_selection.hpp"
#include "labmm/core/robot/inverse_kinematics.hpp"
#include "labmm/drivers/can_wheels/base_controller.hpp"
#include "labmm/drivers/gripper/hande_driver.hpp"
#include "labmm/planners/collision/scene.hpp"
#include "labmm/planners/grasp/grasp_family.hpp"
#include "mission/camera_view.hpp"
#include "mission/mission_logic.hpp"
#include "mission/pose_codec.hpp"
#include "tasks/arm_task.hpp"
#include "tasks/base_task.hpp"
#include "tasks/can_receive_task.hpp"
#include "tasks/gripper_task.hpp"
#include "tasks/mission_task.hpp"
#include "tasks/navigator_task.hpp"
#include "tasks/perception_task.hpp"
#include "tasks/planning_task.hpp"
#include "wiring/mission_task_table.hpp"

namespace labmm::firmware {

namespace rt = core::runtime;
namespace robot = core::robot;

namespace {

// The observation posture: the camera looking at options.observe_target_m (camera_view.hpp),
// on the branch nearest the reference posture.
robot::Joints solve_observe(const robot::ArmModel& model, const robot::ArmFrames& frames,
                            const MissionOptions& o) {
  const Eigen::Vector3d target(o.observe_target_m[0], o.observe_target_m[1], o.observe_target_m[2]);
  const robot::Pose cam = mission::look_at_camera(target, o.observe_stand_off_m,
                                                  o.view_elevation_rad, -Eigen::Vector3d::UnitY());
  const robot::Pose flange = cam * frames.T_flange_camera.inverse();
  const robot::Joints ref = mission::to_joints(o.observe_branch_q_rad);
  const robot::IkSolutions sols = robot::solve_ik(model, flange, ref[5]);
  const robot::NearestBranch nb =
      robot::nearest_branch(model, sols, ref, robot::default_branch_weights());
  if (nb.index < 0) {
    throw std::invalid_argument("mission.observe_target_m: the observation pose is out of reach");
  }
  return nb.q;
}

// The canonical edge grasp (mission_options.hpp): tool z (approach) along the object's +y, tool
// y (closing) along its normal, so the fingers close across the thickness.
planners::grasp::GraspFamily edge_grasp(const MissionOptions& o, double object_height_m) {
  planners::grasp::GraspFamily f;
  robot::Pose T = robot::Pose::Identity();
  T.linear().col(0) = Eigen::Vector3d(-1.0, 0.0, 0.0);
  T.linear().col(1) = Eigen::Vector3d(0.0, 0.0, 1.0);
  T.linear().col(2) = Eigen::Vector3d(0.0, 1.0, 0.0);
  T.translation() = Eigen::Vector3d(0.0, -0.5 * object_height_m + o.grasp_edge_depth_m,
                                    -0.5 * o.object_thickness_m);
  f.T_object_tcp = T;
  f.opening_m = o.grasp_opening_m;
  f.stand_off_m = o.pre_grasp_m;
  f.yaw_period_rad = 2.0 * 3.14159265358979323846;
  f.yaw_half_range_rad = o.grasp_yaw_half_range_rad;
  f.offset_min_m = -o.grasp_offset_range_m;
  f.offset_max_m = o.grasp_offset_range_m;
  f.tilt_tolerance_rad = o.grasp_tilt_tolerance_rad;
  return f;
}

}  // namespace

MissionSystem::MissionSystem(MissionBackends b, MissionOptions options, rt::TopicLogMode log_mode)
    : options_(options), model_(robot::ur5e_model()), log_(log_mode) {
  frames_.T_flange_camera = b.flange_T_camera;
  frames_.T_base_mount = b.base_T_arm;
  observe_q_ = solve_observe(model_, frames_, options_);

  table_ =
      std::make_unique<rt::TaskTable>(mission_task_table(), kMissionBaseFrameUs, kMissionCores);
  // The topics, from the topic table; every side below is checked against it.
  topics_ = std::make_unique<MissionTopics>(mission_topics::kRows, *table_);
  MissionTopics& t = *topics_;
  t.attach_hashed(log_);  // the run hash: the hashed rows, in id order
  constexpr std::uint16_t kOutside = rt::kOutsideExecutive;
  operator_writer_ = std::make_unique<rt::LatestWriter<rt::OperatorMsg>>(
      t.out<kOperatorTopic>(kOutside), "operator");
  object_pose_ = &t.in<kObjectPoseTopic>(kOutside);
  mission_status_ = &t.in<kMissionStatusTopic>(kOutside);
  arm_state_ = &t.in<kArmStateTopic>(kOutside);
  gripper_status_ = &t.in<kGripperStatusTopic>(kOutside);
  arm_progress_ = &t.in<kArmProgressTopic>(kOutside);

  ur_ = std::make_unique<drivers::ur::UrDriver>(b.ur_config, b.ur_streams);
  base_ = std::make_unique<drivers::can_wheels::BaseController>(b.base_can, b.base_config);
  hande_ = std::make_unique<drivers::gripper::HandeDriver>(b.gripper_port,
                                                           drivers::gripper::HandeConfig{});
  logic_ = std::make_unique<mission::MissionLogic>(model_, frames_, options_, observe_q_);

  constexpr std::uint16_t kArm = kMissionArmTask;
  arm_task_ = std::make_unique<ArmTask>(*ur_, model_, t.in<kArmCommandTopic>(kArm),
                                        t.out<kArmStateTopic>(kArm), t.out<kArmProgressTopic>(kArm),
                                        t.out<kArmEventsTopic>(kArm));
  can_rx_task_ = std::make_unique<CanReceiveTask>(*base_);
  constexpr std::uint16_t kNav = kMissionNavigatorTask;
  navigator_task_ =
      std::make_unique<NavigatorTask>(t.in<kBaseGoalTopic>(kNav), t.in<kBaseOdometryTopic>(kNav),
                                      t.out<kBaseCommandTopic>(kNav), t.out<kBaseNavTopic>(kNav));
  constexpr std::uint16_t kWheels = kMissionWheelsTask;
  wheels_task_ = std::make_unique<BaseTask>(
      *base_, t.in<kBaseCommandTopic>(kWheels), t.in<kBaseSafetyTopic>(kWheels),
      t.out<kBaseStateTopic>(kWheels), t.out<kBaseOdometryTopic>(kWheels));
  constexpr std::uint16_t kGripper = kMissionGripperTask;
  gripper_task_ = std::make_unique<GripperTask>(*hande_, t.in<kGripperCommandTopic>(kGripper),
                                                t.out<kGripperStatusTopic>(kGripper));

  PerceptionSetup ps;
  ps.intrinsics = b.intrinsics;
  ps.object_template = b.object_template;
  ps.object_width_m = b.object_width_m;
  ps.object_height_m = b.object_height_m;
  ps.flange_T_camera = b.flange_T_camera;
  ps.seed = options_.seed;
  ps.stopwatch = b.latency_clock;
  constexpr std::uint16_t kPerception = kMissionPerceptionTask;
  perception_task_ = std::make_unique<PerceptionTask>(
      b.camera, model_, ps, t.in<kArmStateTopic>(kPerception),
      t.in<kMissionStatusTopic>(kPerception), t.out<kObjectPoseTopic>(kPerception),
      t.out<kObjectInBaseTopic>(kPerception));

  PlanningSetup pl;
  pl.frames = frames_;
  // The lab scene, moved so that the base stands at the workstation (the robot's own body and
  // the floor stay with the robot).
  pl.scene = planners::collision::default_lab_scene();
  const Eigen::Vector3d shift(-options_.scene_base_x_m, -options_.scene_base_y_m, 0.0);
  for (auto& o : pl.scene.objects) {
    if (o.name != "ridgeback" && o.name != "floor") o.pose.pretranslate(shift);
  }
  // The collision model's hand is turned to where the hand-eye calibration puts the camera (its
  // capsule sits on the flange's +y at hand_yaw 0).
  const Eigen::Vector3d cam = b.flange_T_camera.translation();
  pl.hand_yaw_rad = std::atan2(cam.y(), cam.x()) - 0.5 * 3.14159265358979323846;
  pl.family = edge_grasp(options_, b.object_height_m);
  pl.seed = options_.seed;
  constexpr std::uint16_t kPlanning = kMissionPlanningTask;
  planning_task_ = std::make_unique<PlanningTask>(
      model_, pl, t.in<kPlanningRequestTopic>(kPlanning), t.out<kGraspChoiceTopic>(kPlanning),
      t.out<kGraspResultTopic>(kPlanning), t.out<kPlanResultTopic>(kPlanning));

  constexpr std::uint16_t kMission = kMissionMissionTask;
  mission_task_ = std::make_unique<MissionTask>(
      *logic_,
      MissionTaskTopics{t.in<kArmStateTopic>(kMission), t.in<kArmProgressTopic>(kMission),
                        t.in<kObjectInBaseTopic>(kMission), t.in<kGraspResultTopic>(kMission),
                        t.in<kGraspChoiceTopic>(kMission), t.in<kPlanResultTopic>(kMission),
                        t.in<kGripperStatusTopic>(kMission), t.in<kBaseNavTopic>(kMission),
                        t.in<kOperatorTopic>(kMission), t.in<kBaseStateTopic>(kMission),
                        t.in<kArmEventsTopic>(kMission), t.out<kArmCommandTopic>(kMission),
                        t.out<kPlanningRequestTopic>(kMission),
                        t.out<kGripperCommandTopic>(kMission), t.out<kBaseGoalTopic>(kMission),
                        t.out<kBaseSafetyTopic>(kMission), t.out<kMissionStatusTopic>(kMission)});
  // Every row of the topic table taken, by the writer it names.
  t.check_complete();

  // The task rows bind the objects; the executive's binding is read off them.
  const MissionTaskRows rows = mission_task_rows(
      {arm_task_.get(), can_rx_task_.get(), navigator_task_.get(), wheels_task_.get(),
       gripper_task_.get(), perception_task_.get(), planning_task_.get(), mission_task_.get()});
  for (const MissionTaskRow& row : rows) tasks_by_id_.at(row.spec.id) = row.task;
}

MissionSystem::~MissionSystem() = default;

bool MissionSystem::finished() const {
  return logic_->finished();
}

std::string_view MissionSystem::outcome() const {
  return mission::outcome_of(logic_->state());
}

std::string_view MissionSystem::state() const {
  return mission::to_string(logic_->state());
}

std::size_t MissionSystem::event_count() const {
  return logic_->events().size();
}

std::vector<MissionEvent> MissionSystem::events(std::int64_t origin_ns) const {
  std::vector<MissionEvent> out;
  for (const rt::MissionEventMsg& e : logic_->events()) {
    out.push_back({static_cast<double>(e.stamp_ns - origin_ns) * 1e-9, mission::to_string(e.state),
                   mission::to_string(e.reason)});
  }
  return out;
}

void MissionSystem::request_abort() {
  operator_input_.abort = true;
  operator_writer_->publish_now(operator_input_);
}

void MissionSystem::set_base_estop(bool pressed) {
  operator_input_.estop_pressed = pressed;
  operator_writer_->publish_now(operator_input_);
}

void MissionSystem::request_base_enable() {
  ++operator_input_.enable_requests;
  operator_writer_->publish_now(operator_input_);
}

std::uint64_t MissionSystem::perception_frames() const {
  return perception_task_->frames();
}

const std::vector<double>& MissionSystem::perception_latencies_ms() const {
  return perception_task_->latencies_ms();
}

}  // namespace labmm::firmware
