#pragma once
// Scoring one simulated trial against ground truth (INTERFACES.md §3), outside the controller:
// `labmm sim` feeds it the truth at every rendered camera frame, every pose the perception task
// published, and the truth every executive frame; it never feeds anything back.
//   frame      a camera frame the perception task processed;
//   positive   the object's visible fraction ≥ 0.5 in that frame (truth at its capture);
//   negative   under 0.02 visible: the object is out of view (or absent from the cell), so a
//              detection is a false positive and none a true negative;
//   partial    between the two: a detection is neither right nor wrong (a third of a cover is
//              still the cover), so the frame counts in neither precision nor recall;
//   tracking   frames processed while the mission tracks/follows (track, choose_grasp, plan),
//              before the gripper occludes the object (and with the object positive: one that
//              left the view is not a tracking frame); ok = pose error ≤ 6 mm;
//   pose error translation error of the object frame in the camera frame, per true positive;
//   grasp      success = the object lifted ≥ 5 cm and held so for ≥ 2 s between both fingers
//              (truth) with the gripper reporting an object (held_s is the longest such
//              stretch).
#include <cstdint>
#include <vector>

#include "labmm/core/runtime/messages/mission_msgs.hpp"
#include "labmm/core/runtime/messages/perception_msgs.hpp"
#include "labmm/drivers/sim/world/sim_cell.hpp"

namespace labmm::firmware::mission {

struct TrialScore {
  std::uint64_t frames = 0;
  std::uint64_t true_positives = 0;
  std::uint64_t false_positives = 0;
  std::uint64_t false_negatives = 0;
  std::uint64_t true_negatives = 0;
  std::uint64_t partial_frames = 0;  // partly visible: not scored for precision and recall
  std::uint64_t tracking_frames = 0;
  std::uint64_t tracking_ok_frames = 0;
  std::vector<double> pose_error_mm;
  double lift_m = 0.0;  // the highest lift while held
  double held_s = 0.0;  // the longest stretch lifted ≥ 5 cm between the fingers, reported held
  bool grasp_success = false;
};

class TrialScorer {
 public:
  static constexpr double kPositiveVisibleFraction = 0.5;
  static constexpr double kNegativeVisibleFraction = 0.02;
  static constexpr double kTrackingOkMm = 6.0;
  static constexpr double kLiftM = 0.05;
  static constexpr double kHoldS = 2.0;

  // The truth at the capture of camera frame `sequence` (the camera's own numbering).
  void on_frame_rendered(std::uint64_t sequence, const drivers::sim::world::GroundTruth& truth);
  // A pose the perception task published; `state` is the mission's state when it was processed.
  void on_pose(const core::runtime::ObjectPoseMsg& pose, core::runtime::MissionState state);
  // Every executive frame: the truth now and whether the gripper reports an object.
  void on_tick(const drivers::sim::world::GroundTruth& truth, bool gripper_holding, double dt_s);

  const TrialScore& score() const { return score_; }

 private:
  struct Rendered {
    std::uint64_t sequence = 0;
    double visible_fraction = 0.0;
    bool occluded_by_gripper = false;
    Eigen::Vector3d camera_t_object = Eigen::Vector3d::Zero();
  };
  std::vector<Rendered> rendered_;  // in sequence order
  TrialScore score_;
  double stretch_s_ = 0.0;
};

}  // namespace labmm::firmware::mission
