#pragma once
// Online grasp selection: among the members of a grasp family (yaw, offset, tilt) and the IK
// branches, the configuration that keeps farthest from singularities and joint limits and
// nearest to the current configuration (grasp_objective.hpp), reachable and clear of the scene.
//
// The search, in bounded slices (step(max_evaluations) spends at most that many evaluations; one
// evaluation = one IK solve plus scoring, and the clearance query when one is needed):
//   1. prescreen: a coarse lattice over yaw (one symmetry period when the family is axial, else
//      every copy) and tilt; one IK solve scores all 8 branches; the best few per branch are kept;
//   2. starts: the best distinct (branch, yaw modulo the period) candidates that are clear of the
//      scene, plus the previous choice when following;
//   3. local: NLopt from each start on its branch (LN_COBYLA with the clearance, singularity-floor
//      and tilt-cone constraints; or LN_BOBYQA / LN_SBPLX on a penalised objective), a bounded
//      number of evaluations per start, nlopt::srand(seed) before each run; a run cut by the end
//      of a slice is re-run in the next slice from the same start, a memo answering the points
//      NLopt asks again, so a sliced selection equals the one run to completion, bit for bit;
//   4. finish: for an axial family the symmetry copies (θ6 ± k·period) are compared, the best
//      feasible result wins unless following and the previous branch is within `hysteresis` of it.
// The selector's own code does not allocate after construction; NLopt allocates its work arrays
// inside each local run (a few hundred bytes for 4 variables).
#include <array>
#include <cstdint>
#include <memory>

#include "labmm/core/robot/dh_model.hpp"
#include "labmm/core/robot/frames.hpp"
#include "labmm/planners/grasp/clearance_model.hpp"
#include "labmm/planners/grasp/grasp_angles.hpp"
#include "labmm/planners/grasp/grasp_family.hpp"
#include "labmm/planners/grasp/grasp_objective.hpp"

namespace labmm::planners::grasp {

enum class LocalAlgorithm : std::uint8_t { kCobyla, kBobyqa, kSbplx };

struct SelectorConfig {
  ObjectiveWeights weights{};
  Constraints constraints{};
  LocalAlgorithm algorithm = LocalAlgorithm::kCobyla;
  double prescreen_yaw_step_rad = 0.2;   // 11.5°: 16 yaws over a π period
  double prescreen_tilt_fraction = 0.6;  // ring of 4 tilts at this fraction of the tolerance
  int kept_per_branch = 4;               // prescreen candidates kept per (family, branch)
  int starts = 3;
  // A prescreen candidate this far inside the clearance margin may still start a local run (the
  // clearance is signed: COBYLA climbs out); 0: clear starts only.
  double start_clearance_tolerance_m = 0.02;
  int local_evaluations = 40;  // per start
  double hysteresis = 0.1;     // objective units (log manipulability: about 10 %)
  std::uint64_t seed = 1;
};

struct GraspRequest {
  Pose T_base_object = Pose::Identity();  // object frame in the arm's DH base frame
  const GraspFamily* families = nullptr;  // the object's grasp library entry
  int family_count = 0;
  const Joints* q_current_rad = nullptr;  // optional: distance term and ±2π aliases
  bool follow = false;  // the object moved since the last selection: keep its branch if close
};

struct GraspChoice {
  Infeasible status = Infeasible::kUnreachable;  // kNone: a feasible grasp
  int family = -1;
  GraspParams params{};
  int branch = -1;
  Pose T_base_tcp = Pose::Identity();
  Pose T_base_flange = Pose::Identity();
  Pose T_base_pre_grasp = Pose::Identity();  // TCP backed off by the family's stand-off
  ConfigScore score{};
  double clearance_m = 0.0;
  GraspAngles angles{};  // the source's ψ, θ, φ of T_base_tcp
  int evaluations = 0;   // spent on this selection
  bool kept_previous_branch = false;
  bool ok() const { return status == Infeasible::kNone; }
};

enum class StepResult : std::uint8_t { kWorking, kDone };

class GraspSelector {
 public:
  static constexpr int kMaxFamilies = 4;
  static constexpr int kBranches = 8;
  static constexpr int kMaxKept = 8;  // per (family, branch)
  static constexpr int kMaxStarts = 6;

  // clearance may be null (no scene). The model, frames and clearance must outlive the selector.
  GraspSelector(const core::robot::ArmModel& model, const core::robot::ArmFrames& frames,
                ClearanceModel* clearance, const SelectorConfig& config = {});
  ~GraspSelector();
  GraspSelector(const GraspSelector&) = delete;
  GraspSelector& operator=(const GraspSelector&) = delete;

  // Begins a selection; false (and nothing started) when the request is malformed (no family,
  // more than kMaxFamilies). The families and q_current must stay valid until kDone.
  bool start(const GraspRequest& request);
  // Spends at most max_evaluations (≥ 1) evaluations; kDone when result() holds the choice.
  StepResult step(int max_evaluations);
  // start() then step() to completion.
  const GraspChoice& select(const GraspRequest& request);

  const GraspChoice& result() const { return result_; }
  // Evaluations spent so far on the selection in progress (or the last one).
  int evaluations_spent() const;
  // Forget the previous choice (the next `follow` request starts fresh).
  void reset_follow() { has_previous_ = false; }
  const SelectorConfig& config() const { return config_; }
  void set_config(const SelectorConfig& config) { config_ = config; }

  // One evaluation outside a selection (tests, benchmark reference): the best feasible branch of
  // this family member, or with branch ≥ 0 that branch only. Does not count evaluations.
  GraspChoice evaluate(const GraspRequest& request, int family, const GraspParams& params,
                       int branch = -1);

  struct Impl;  // NLopt state; public so the .cpp's callbacks can name it

 private:
  const core::robot::ArmModel* model_;
  core::robot::ArmFrames frames_;
  ClearanceModel* clearance_;
  SelectorConfig config_;
  GraspChoice result_{};
  GraspChoice previous_{};
  bool has_previous_ = false;
  std::unique_ptr<Impl> impl_;
};

}  // namespace labmm::planners::grasp
