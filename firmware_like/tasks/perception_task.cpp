#include "tasks/perception_task.hpp"

#include <cmath>

#include <opencv2/core/utility.hpp>

#include "labmm/core/robot/forward_kinematics.hpp"
#include "mission/pose_codec.hpp"
#include "tasks/template_feature_cache.hpp"

namespace labmm::firmware {

namespace rt = core::runtime;
namespace robot = core::robot;
namespace vision = core::vision;

PerceptionTask::PerceptionTask(rt::RgbdSource& camera, const robot::ArmModel& model,
                               PerceptionSetup setup, const rt::Latest<rt::ArmStateMsg>& arm_state,
                               const rt::Latest<rt::MissionStatusMsg>& mission_status,
                               ObjectPoseTopic& object_pose, ObjectInBaseTopic& object_in_base)
    : camera_(camera),
      model_(model),
      setup_(std::move(setup)),
      arm_state_(arm_state),
      mission_status_(mission_status),
      object_pose_(object_pose, "perception"),
      object_in_base_(object_in_base, "perception") {}

bool PerceptionTask::wanted(rt::MissionState s) {
  // While the base drives too, although nothing reads a detection then: the camera already
  // sees the book from the start posture, so those frames are cheap tracking updates, and the
  // track they build makes the first follow goal at search a settled one. (Without them the
  // first goals come from fresh detections while the arm turns, and on the emulated UR5e the
  // wrist fell into a ±0.2 rad limit cycle: docs/mission.md.)
  switch (s) {
    case rt::MissionState::kNavigate:
    case rt::MissionState::kSearch:
    case rt::MissionState::kDetect:
    case rt::MissionState::kTrack:
    case rt::MissionState::kChooseGrasp:
    case rt::MissionState::kPlan:
    case rt::MissionState::kLost:
      return true;
    default:
      return false;
  }
}

void PerceptionTask::init() {
  // The task table gives perception one core. OpenCV would otherwise fan SIFT's blurs and
  // pyramids out over a TBB pool on every core, onto the core of the 500 Hz arm driver too, and
  // a campaign's parallel trials would fight over those threads. (Process-wide, which is what a
  // single-core perception task means.)
  cv::setNumThreads(1);
  // The template's features come from the process's cache (extracted once per process, or
  // once per campaign by the fork server's parent); the FLANN index is built here from them,
  // per trial (FLANN draws from cv::theRNG(), which the detector reseeds from this seed).
  template_ = std::make_unique<vision::PlanarTemplate>(
      "object", setup_.object_template, setup_.object_width_m, setup_.object_height_m);
  detector_ = std::make_unique<vision::PlanarDetector>(perception_detector_config(setup_.seed));
  const vision::TemplateFeatures features =
      TemplateFeatureCache::process().features(*template_, *detector_);
  cv::theRNG().state = setup_.seed;
  detector_->add_template(*template_, features);
  tracker_ = std::make_unique<vision::PlanarTracker>(*detector_);
  latencies_ms_.reserve(setup_.latency_capacity);
}

void PerceptionTask::step(const rt::Tick& tick) {
  // The mission's state first: a frame nobody wants is not even taken from the camera (the
  // simulated camera then never renders it; a real source just overwrites its buffer).
  rt::MissionStatusMsg mission;
  if (!mission_status_.read(tick, mission) || !wanted(mission.state)) {
    have_previous_ = false;
    return;
  }
  rt::RgbdFrame frame;
  if (camera_.try_next(frame) != rt::FrameStatus::kOk || frame.colour.data == nullptr) return;
  ++frames_;
  const std::int64_t t0 = setup_.stopwatch != nullptr ? setup_.stopwatch->now_ns() : 0;

  vision::FrameView view;
  const int type = frame.colour.channels == 1 ? CV_8UC1 : CV_8UC3;
  view.image = cv::Mat(frame.colour.height, frame.colour.width, type,
                       const_cast<std::uint8_t*>(frame.colour.data),
                       static_cast<std::size_t>(frame.colour.stride_bytes));
  if (frame.depth.data != nullptr) {
    view.depth = cv::Mat(frame.depth.height, frame.depth.width, CV_16UC1,
                         const_cast<std::uint16_t*>(frame.depth.data),
                         static_cast<std::size_t>(frame.depth.stride_bytes));
    view.depth_unit_m = frame.depth.depth_unit_m;
  }
  view.camera = setup_.intrinsics;
  if (frame.intrinsics.fx_px > 0.0) {
    view.camera.fx_px = frame.intrinsics.fx_px;
    view.camera.fy_px = frame.intrinsics.fy_px;
    view.camera.cx_px = frame.intrinsics.cx_px;
    view.camera.cy_px = frame.intrinsics.cy_px;
  }
  view.camera.width_px = frame.colour.width;
  view.camera.height_px = frame.colour.height;

  const vision::TrackUpdate u = tracker_->update(view);
  const vision::Detection& d = u.detection;

  rt::ObjectPoseMsg pose;
  pose.stamp_ns = frame.stamp_ns;
  pose.frame_sequence = frame.sequence;
  pose.state = u.state == vision::TrackState::kTracking ? rt::PerceptionState::kTracking
               : u.state == vision::TrackState::kLost   ? rt::PerceptionState::kLost
                                                        : rt::PerceptionState::kSearching;
  pose.detected = d.detected;
  pose.has_pose = d.detected && d.has_pose;
  pose.pose_method = static_cast<std::uint8_t>(d.pose_method);
  pose.template_id = d.template_index;
  pose.inliers = d.inliers;
  pose.confidence = d.confidence;
  pose.latency_ns = 0;  // wall time stays off the topics (see the header)
  if (pose.has_pose) {
    pose.t_m = {d.pose.t_m[0], d.pose.t_m[1], d.pose.t_m[2]};
    pose.q_xyzw = d.pose.quaternion_xyzw();
    pose.rpy_deg = d.pose.rpy_deg();
  }
  if (d.detected) {
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) pose.h_row_major[static_cast<std::size_t>(r * 3 + c)] = d.h(r, c);
    for (std::size_t i = 0; i < 4; ++i) {
      pose.corners_px[2 * i] = d.corners[i].x;
      pose.corners_px[2 * i + 1] = d.corners[i].y;
    }
  }

  rt::ObjectInBaseMsg in_base;
  in_base.stamp_ns = frame.stamp_ns;
  in_base.frame_sequence = frame.sequence;
  in_base.detected = pose.has_pose;
  in_base.tracking = pose.has_pose && u.state == vision::TrackState::kTracking && !u.redetected;
  rt::ArmStateMsg arm;
  if (pose.has_pose && arm_state_.read(tick, arm)) {
    robot::Pose cam_T_obj = robot::Pose::Identity();
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) cam_T_obj.matrix()(r, c) = d.pose.r(r, c);
      cam_T_obj.matrix()(r, 3) = d.pose.t_m[r];
    }
    const robot::Pose base_T_obj = robot::fk_flange(model_, mission::to_joints(arm.q_rad)) *
                                   setup_.flange_T_camera * cam_T_obj;
    in_base.T_base_object = mission::to_row_major(base_T_obj);
    const Eigen::Vector3d p = base_T_obj.translation();
    if (have_previous_ && frame.stamp_ns > previous_stamp_ns_) {
      const double dt = static_cast<double>(frame.stamp_ns - previous_stamp_ns_) * 1e-9;
      // First-order low-pass (time constant ~0.1 s) over the frame-to-frame difference: the
      // pose noise is sub-millimetre, so the velocity needs a little smoothing to judge
      // "still".
      const double alpha = dt / (dt + 0.1);
      velocity_ = (1.0 - alpha) * velocity_ + alpha * (p - previous_position_) / dt;
    } else {
      velocity_.setZero();
    }
    have_previous_ = true;
    previous_stamp_ns_ = frame.stamp_ns;
    previous_position_ = p;
    in_base.velocity_mps = {velocity_.x(), velocity_.y(), velocity_.z()};
    in_base.speed_mps = velocity_.norm();
  } else {
    in_base.detected = false;
    have_previous_ = false;
  }
  object_pose_.publish(tick, pose);
  object_in_base_.publish(tick, in_base);

  if (setup_.stopwatch != nullptr && latencies_ms_.size() < latencies_ms_.capacity()) {
    latencies_ms_.push_back(static_cast<double>(setup_.stopwatch->now_ns() - t0) * 1e-6);
  }
}

}  // namespace labmm::firmware
