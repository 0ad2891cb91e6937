#pragma once
// The perception task (100 Hz, core 1; works only when the camera has a new frame, 30 Hz):
// frame → PlanarTracker (tracking, with a full detection when it loses the object) → the object
// pose in the camera frame (ObjectPoseMsg) and, through FK of the arm's joints and the hand-eye
// calibration, in the arm's DH base frame (ObjectInBaseMsg, with a finite-difference velocity).
//
// Wall-time latency of each pose update is measured with an injected stopwatch (a hal Clock) and
// kept beside the topics, never on them: the topics (and so the run hash) hold only
// deterministic values. Perception works only while the mission needs it (wanted()). OpenCV
// allocates inside detection and tracking; this task is the one cyclic task that is not
// allocation-free (docs/mission.md says why it is acceptable here: it runs alone on its core's
// lowest-latency-critical slot and its buffers stabilise).
#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <vector>

#include "labmm/core/robot/dh_model.hpp"
#include "labmm/core/robot/types.hpp"
#include "labmm/core/runtime/cyclic_task.hpp"
#include "labmm/core/runtime/hal/clock.hpp"
#include "labmm/core/runtime/hal/rgbd_source.hpp"
#include "labmm/core/runtime/latest.hpp"
#include "labmm/core/runtime/latest_reader.hpp"
#include "labmm/core/runtime/latest_writer.hpp"
#include "labmm/core/runtime/messages/arm_msgs.hpp"
#include "labmm/core/runtime/messages/mission_msgs.hpp"
#include "labmm/core/runtime/messages/perception_msgs.hpp"
#include "labmm/core/vision/camera_intrinsics.hpp"
#include "labmm/core/vision/planar_detector.hpp"
#include "labmm/core/vision/planar_template.hpp"
#include "labmm/core/vision/planar_tracker.hpp"

namespace labmm::firmware {

using ObjectPoseTopic = core::runtime::Latest<core::runtime::ObjectPoseMsg>;
using ObjectInBaseTopic = core::runtime::Latest<core::runtime::ObjectInBaseMsg>;

struct PerceptionSetup {
  core::vision::CameraIntrinsics intrinsics;
  cv::Mat object_template;
  double object_width_m = 0.0;
  double object_height_m = 0.0;
  core::robot::Pose flange_T_camera = core::robot::Pose::Identity();
  std::uint64_t seed = 1;
  const core::runtime::Clock* stopwatch = nullptr;  // wall clock for latency; null: not measured
  std::size_t latency_capacity = 1 << 16;           // frames whose latency is kept
};

class PerceptionTask final : public core::runtime::CyclicTask {
 public:
  PerceptionTask(core::runtime::RgbdSource& camera, const core::robot::ArmModel& model,
                 PerceptionSetup setup,
                 const core::runtime::Latest<core::runtime::ArmStateMsg>& arm_state,
                 const core::runtime::Latest<core::runtime::MissionStatusMsg>& mission_status,
                 ObjectPoseTopic& object_pose, ObjectInBaseTopic& object_in_base);

  // Frames are processed while the mission looks for or follows the object (navigate to plan,
  // and lost); in the other states they are not taken from the camera at all: from the approach
  // on the gripper fills the view and the grasp is committed.
  static bool wanted(core::runtime::MissionState s);

  void init() override;
  void step(const core::runtime::Tick& tick) override;

  std::uint64_t frames() const { return frames_; }
  // Pose-update wall latency per processed frame (ms), in frame order (up to the capacity).
  const std::vector<double>& latencies_ms() const { return latencies_ms_; }

 private:
  core::runtime::RgbdSource& camera_;
  const core::robot::ArmModel& model_;
  PerceptionSetup setup_;
  core::runtime::LatestReader<core::runtime::ArmStateMsg> arm_state_;
  core::runtime::LatestReader<core::runtime::MissionStatusMsg> mission_status_;
  core::runtime::LatestWriter<core::runtime::ObjectPoseMsg> object_pose_;
  core::runtime::LatestWriter<core::runtime::ObjectInBaseMsg> object_in_base_;
  std::unique_ptr<core::vision::PlanarTemplate> template_;
  std::unique_ptr<core::vision::PlanarDetector> detector_;
  std::unique_ptr<core::vision::PlanarTracker> tracker_;
  std::vector<double> latencies_ms_;
  std::uint64_t frames_ = 0;
  bool have_previous_ = false;
  std::int64_t previous_stamp_ns_ = 0;
  Eigen::Vector3d previous_position_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_ = Eigen::Vector3d::Zero();
};

}  // namespace labmm::firmware
