#pragma once
// MissionSystem: the mission's topics, drivers, tasks and two-core task table, built from hal
// endpoints only (INTERFACES.md §5), so the same wiring runs on the simulation (`labmm sim`:
// VirtualExecutive on SimCell's clock) and on the robot (`labmm run`: WallClockExecutive).
// Nothing here names a simulated type.
//
// The dataflow is two tables: the task table (mission_task_table.hpp, each row bound to its task
// object) and the topic table (mission_topic_table.hpp), from which the topics are created, each
// task is handed only the sides its rows list, and the hashed topics are attached to one
// TopicLog in id order: its hash is the run hash (ordered publication chain under the
// single-threaded virtual executive; per-topic lanes under the wall-clock executive, where two
// cores publish at once — MissionOptions-independent, chosen by `log_mode`).
#include <array>
#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "labmm/core/robot/dh_model.hpp"
#include "labmm/core/robot/frames.hpp"
#include "labmm/core/runtime/cyclic_task.hpp"
#include "labmm/core/runtime/hal/can_port.hpp"
#include "labmm/core/runtime/hal/clock.hpp"
#include "labmm/core/runtime/hal/register_port.hpp"
#include "labmm/core/runtime/hal/rgbd_source.hpp"
#include "labmm/core/runtime/latest.hpp"
#include "labmm/core/runtime/latest_writer.hpp"
#include "labmm/core/runtime/messages/gripper_msgs.hpp"
#include "labmm/core/runtime/messages/mission_msgs.hpp"
#include "labmm/core/runtime/messages/perception_msgs.hpp"
#include "labmm/core/runtime/task_table.hpp"
#include "labmm/core/runtime/topic_log.hpp"
#include "labmm/core/vision/camera_intrinsics.hpp"
#include "labmm/drivers/can_wheels/base_config.hpp"
#include "labmm/drivers/ur/ur_driver.hpp"
#include "mission/mission_options.hpp"
#include "wiring/mission_task_table.hpp"
#include "wiring/mission_topic_table.hpp"

namespace labmm::drivers::can_wheels {
class BaseController;
}
namespace labmm::drivers::gripper {
class HandeDriver;
}

namespace labmm::firmware {

namespace mission {
class MissionLogic;
}
class ArmTask;
class BaseTask;
class CanReceiveTask;
class NavigatorTask;
class GripperTask;
class PerceptionTask;
class PlanningTask;
class MissionTask;

struct MissionBackends {  // everything the controller touches
  core::runtime::CanPort& base_can;
  drivers::can_wheels::BaseConfig base_config;
  drivers::ur::UrDriverStreams ur_streams;
  drivers::ur::UrDriverConfig ur_config;
  core::runtime::RegisterPort& gripper_port;
  core::runtime::RgbdSource& camera;
  core::vision::CameraIntrinsics intrinsics;
  cv::Mat object_template;
  double object_width_m;
  double object_height_m;
  Eigen::Isometry3d flange_T_camera;
  Eigen::Isometry3d base_T_arm;
  // Added by the mission branch: a wall clock for the perception latency figure (kept off the
  // topics); null: latency not measured.
  const core::runtime::Clock* latency_clock = nullptr;
};

// One state change of the mission, for progress lines and the JSON.
struct MissionEvent {
  double t_s;
  std::string_view state;
  std::string_view reason;
};

class MissionSystem {
 public:
  MissionSystem(MissionBackends backends, MissionOptions options,
                core::runtime::TopicLogMode log_mode = core::runtime::TopicLogMode::kOrdered);
  ~MissionSystem();
  MissionSystem(const MissionSystem&) = delete;
  MissionSystem& operator=(const MissionSystem&) = delete;

  const core::runtime::TaskTable& table() const { return *table_; }
  std::span<core::runtime::CyclicTask* const> tasks_by_id() { return tasks_by_id_; }

  bool finished() const;             // reached a terminal state
  std::string_view outcome() const;  // "success", "lost_object", ... ("running" before)
  std::string_view state() const;    // the current state's name
  // State changes so far (t_s from `origin_ns`, the executive's start).
  std::vector<MissionEvent> events(std::int64_t origin_ns = 0) const;
  std::size_t event_count() const;
  // The topic-log hash of the run so far: 16 hex digits, and the number.
  std::string hash_hex() const { return log_.hex(); }
  std::uint64_t hash() const { return log_.hash(); }
  const core::runtime::TopicLog& topic_log() const { return log_; }

  // Operator input (from outside the executive: a button, a signal handler's flag, a test),
  // from one thread: abort the mission; press or release the base's e-stop (it latches in the
  // base controller, and the mission ends with outcome base_fault, reason base_estop); ask the
  // base to re-enable after an e-stop or a fault.
  void request_abort();
  void set_base_estop(bool pressed);
  void request_base_enable();

  // The topic table as wired (names, writers, readers), and the task rows' names by id.
  const core::runtime::TopicTable& topic_table() const { return topics_->table(); }

  // For scoring and reports (read between executive steps, never by the controller).
  // (The topic table lists "outside" among these topics' readers.)
  const core::runtime::Latest<core::runtime::ObjectPoseMsg>& object_pose_topic() const {
    return *object_pose_;
  }
  const core::runtime::Latest<core::runtime::MissionStatusMsg>& mission_status_topic() const {
    return *mission_status_;
  }
  const core::runtime::Latest<core::runtime::ArmStateMsg>& arm_state_topic() const {
    return *arm_state_;
  }
  const core::runtime::Latest<core::runtime::GripperStatusMsg>& gripper_status_topic() const {
    return *gripper_status_;
  }
  const core::runtime::Latest<core::runtime::ArmProgressMsg>& arm_progress_topic() const {
    return *arm_progress_;
  }
  std::uint64_t perception_frames() const;
  const std::vector<double>& perception_latencies_ms() const;
  const core::robot::ArmModel& arm_model() const { return model_; }
  const core::robot::ArmFrames& arm_frames() const { return frames_; }
  const MissionOptions& options() const { return options_; }
  const core::robot::Joints& observe_q() const { return observe_q_; }

 private:
  MissionOptions options_;
  core::robot::ArmModel model_;
  core::robot::ArmFrames frames_;
  core::robot::Joints observe_q_;
  core::runtime::TopicLog log_;

  // The task table's schedule, then the topics made from the topic table.
  std::unique_ptr<core::runtime::TaskTable> table_;
  std::unique_ptr<MissionTopics> topics_;
  std::unique_ptr<core::runtime::LatestWriter<core::runtime::OperatorMsg>> operator_writer_;
  core::runtime::OperatorMsg operator_input_{};
  const core::runtime::Latest<core::runtime::ObjectPoseMsg>* object_pose_ = nullptr;
  const core::runtime::Latest<core::runtime::MissionStatusMsg>* mission_status_ = nullptr;
  const core::runtime::Latest<core::runtime::ArmStateMsg>* arm_state_ = nullptr;
  const core::runtime::Latest<core::runtime::GripperStatusMsg>* gripper_status_ = nullptr;
  const core::runtime::Latest<core::runtime::ArmProgressMsg>* arm_progress_ = nullptr;

  std::unique_ptr<drivers::ur::UrDriver> ur_;
  std::unique_ptr<drivers::can_wheels::BaseController> base_;
  std::unique_ptr<drivers::gripper::HandeDriver> hande_;
  std::unique_ptr<mission::MissionLogic> logic_;
  std::unique_ptr<ArmTask> arm_task_;
  std::unique_ptr<CanReceiveTask> can_rx_task_;
  std::unique_ptr<NavigatorTask> navigator_task_;
  std::unique_ptr<BaseTask> wheels_task_;
  std::unique_ptr<GripperTask> gripper_task_;
  std::unique_ptr<PerceptionTask> perception_task_;
  std::unique_ptr<PlanningTask> planning_task_;
  std::unique_ptr<MissionTask> mission_task_;
  std::array<core::runtime::CyclicTask*, kMissionTaskCount> tasks_by_id_{};
};

}  // namespace labmm::firmware
