#include "mission/trial_scorer.hpp"

#include <algorithm>

namespace labmm::firmware::mission {

namespace rt = core::runtime;

void TrialScorer::on_frame_rendered(std::uint64_t sequence,
                                    const drivers::sim::world::GroundTruth& truth) {
  rendered_.push_back({sequence, truth.visible_fraction, truth.occluded_by_gripper,
                       truth.camera_T_object.translation()});
}

void TrialScorer::on_pose(const rt::ObjectPoseMsg& pose, rt::MissionState state) {
  const auto it =
      std::lower_bound(rendered_.begin(), rendered_.end(), pose.frame_sequence,
                       [](const Rendered& r, std::uint64_t s) { return r.sequence < s; });
  if (it == rendered_.end() || it->sequence != pose.frame_sequence) return;  // not ours
  ++score_.frames;
  const bool positive = it->visible_fraction >= kPositiveVisibleFraction;
  const bool detected = pose.detected && pose.has_pose;
  double error_mm = 1e9;
  if (detected) {
    const Eigen::Vector3d t(pose.t_m[0], pose.t_m[1], pose.t_m[2]);
    error_mm = (t - it->camera_t_object).norm() * 1000.0;
  }
  const bool negative = it->visible_fraction < kNegativeVisibleFraction;
  if (positive && detected) {
    ++score_.true_positives;
    score_.pose_error_mm.push_back(error_mm);
  } else if (positive) {
    ++score_.false_negatives;
  } else if (!negative) {
    ++score_.partial_frames;
  } else if (detected) {
    ++score_.false_positives;
  } else {
    ++score_.true_negatives;
  }
  const bool following = state == rt::MissionState::kTrack ||
                         state == rt::MissionState::kChooseGrasp ||
                         state == rt::MissionState::kPlan;
  if (following && !it->occluded_by_gripper && positive) {
    ++score_.tracking_frames;
    if (error_mm <= kTrackingOkMm) ++score_.tracking_ok_frames;
  }
}

void TrialScorer::on_tick(const drivers::sim::world::GroundTruth& truth, bool gripper_holding,
                          double dt_s) {
  if (gripper_holding && truth.object_between_fingers) {
    score_.lift_m = std::max(score_.lift_m, truth.object_lift_m);
  }
  // Held means in the fingers: an object lifted by something else (caught on the gripper's
  // body, knocked onto the arm) while the gripper reports a closed grip is not a grasp.
  if (gripper_holding && truth.object_between_fingers && truth.object_lift_m >= kLiftM) {
    stretch_s_ += dt_s;
  } else {
    stretch_s_ = 0.0;
  }
  score_.held_s = std::max(score_.held_s, stretch_s_);
  score_.grasp_success = score_.held_s >= kHoldS - 1e-9;
}

}  // namespace labmm::firmware::mission
