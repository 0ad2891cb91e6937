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

  // The run hash covers every topic, attached in declaration order.
  for (rt::Topic* t : std::initializer_list<rt::Topic*>{
           &arm_state_, &arm_command_, &arm_progress_, &base_command_, &base_safety_, &base_state_,
           &base_odometry_, &base_goal_, &base_nav_, &gripper_command_, &gripper_status_,
           &object_pose_, &object_in_base_, &planning_request_, &grasp_choice_, &grasp_result_,
           &plan_result_, &operator_, &mission_status_}) {
    log_.attach(*t);
  }

  ur_ = std::make_unique<drivers::ur::UrDriver>(b.ur_config, b.ur_streams);
  base_ = std::make_unique<drivers::can_wheels::BaseController>(b.base_can, b.base_config);
  hande_ = std::make_unique<drivers::gripper::HandeDriver>(b.gripper_port,
                                                           drivers::gripper::HandeConfig{});
  logic_ = std::make_unique<mission::MissionLogic>(model_, frames_, options_, observe_q_);

  arm_task_ = std::make_unique<ArmTask>(*ur_, model_, arm_command_, arm_state_, arm_progress_);
  can_rx_task_ = std::make_unique<CanReceiveTask>(*base_);
  navigator_task_ =
      std::make_unique<NavigatorTask>(base_goal_, base_odometry_, base_command_, base_nav_);
  wheels_task_ =
      std::make_unique<BaseTask>(*base_, base_command_, base_safety_, base_state_, base_odometry_);
  gripper_task_ = std::make_unique<GripperTask>(*hande_, gripper_command_, gripper_status_);

  PerceptionSetup ps;
  ps.intrinsics = b.intrinsics;
  ps.object_template = b.object_template;
  ps.object_width_m = b.object_width_m;
  ps.object_height_m = b.object_height_m;
  ps.flange_T_camera = b.flange_T_camera;
  ps.seed = options_.seed;
  ps.stopwatch = b.latency_clock;
  perception_task_ = std::make_unique<PerceptionTask>(
      b.camera, model_, ps, arm_state_, mission_status_, object_pose_, object_in_base_);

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
  planning_task_ = std::make_unique<PlanningTask>(model_, pl, planning_request_, grasp_choice_,
                                                  grasp_result_, plan_result_);

  mission_task_ = std::make_unique<MissionTask>(
      *logic_,
      MissionTaskTopics{arm_state_, arm_progress_, object_in_base_, grasp_result_, grasp_choice_,
                        plan_result_, gripper_status_, base_nav_, operator_, arm_command_,
                        planning_request_, gripper_command_, base_goal_, mission_status_});

  table_ =
      std::make_unique<rt::TaskTable>(mission_task_table(), kMissionBaseFrameUs, kMissionCores);
  tasks_by_id_[kMissionArmTask] = arm_task_.get();
  tasks_by_id_[kMissionCanRxTask] = can_rx_task_.get();
  tasks_by_id_[kMissionNavigatorTask] = navigator_task_.get();
  tasks_by_id_[kMissionWheelsTask] = wheels_task_.get();
  tasks_by_id_[kMissionGripperTask] = gripper_task_.get();
  tasks_by_id_[kMissionPerceptionTask] = perception_task_.get();
  tasks_by_id_[kMissionPlanningTask] = planning_task_.get();
  tasks_by_id_[kMissionMissionTask] = mission_task_.get();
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
  rt::OperatorMsg m;
  m.abort = true;
  operator_writer_.publish_now(m);
}

std::uint64_t MissionSystem::perception_frames() const {
  return perception_task_->frames();
}

const std::vector<double>& MissionSystem::perception_latencies_ms() const {
  return perception_task_->latencies_ms();
}

}  // namespace labmm::firmware
