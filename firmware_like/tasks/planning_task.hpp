#pragma once
// The grasp-selection and planning task (50 Hz, core 1): answers the mission's planning requests
// in bounded slices, one slice per release, so a long search never holds the core:
//   kSelectGrasp   GraspSelector (NLopt, singularity-avoiding) with at most
//                  `grasp_evaluations_per_step` evaluations per release; the answer is the
//                  GraspChoiceMsg plus GraspResultMsg (with the pre-grasp joints from IK,
//                  nearest to the grasp);
//   kPlanToJoints  MotionPlanner (RRT-Connect on the FCL arm model of the lab scene,
//                  `expansions_per_step` per release), shortcut; PlanResultMsg carries the
//                  waypoints (at most ArmCommandMsg::kMaxWaypoints).
// The selector is allocation-free after construction; the motion planner's trees are std
// vectors (planners/motion), so a planning release may allocate — the one other task besides
// perception that does (docs/mission.md).
#include <cstdint>
#include <memory>
#include <vector>

#include "labmm/core/robot/dh_model.hpp"
#include "labmm/core/robot/frames.hpp"
#include "labmm/core/runtime/cyclic_task.hpp"
#include "labmm/core/runtime/latest.hpp"
#include "labmm/core/runtime/latest_reader.hpp"
#include "labmm/core/runtime/latest_writer.hpp"
#include "labmm/core/runtime/messages/grasp_msgs.hpp"
#include "labmm/core/runtime/messages/mission_msgs.hpp"
#include "labmm/planners/collision/scene.hpp"
#include "labmm/planners/grasp/grasp_family.hpp"

namespace labmm::planners::grasp {
class GraspSelector;
class SceneClearance;
}  // namespace labmm::planners::grasp
namespace labmm::planners::motion {
class MotionPlanner;
}

namespace labmm::firmware {

using PlanningRequestTopic = core::runtime::Latest<core::runtime::PlanningRequestMsg>;
using GraspChoiceTopic = core::runtime::Latest<core::runtime::GraspChoiceMsg>;
using GraspResultTopic = core::runtime::Latest<core::runtime::GraspResultMsg>;
using PlanResultTopic = core::runtime::Latest<core::runtime::PlanResultMsg>;

struct PlanningSetup {
  core::robot::ArmFrames frames;        // TCP and camera on the flange
  planners::collision::Scene scene;     // the FCL scene (DH base frame)
  planners::grasp::GraspFamily family;  // the object's grasp
  double hand_yaw_rad = 0.0;            // the hand's mount on the flange (collision::ToolGeometry)
  int grasp_evaluations_per_step = 40;
  std::uint64_t expansions_per_step = 64;
  std::uint64_t max_expansions = 20000;
  std::uint64_t seed = 1;
};

class PlanningTask final : public core::runtime::CyclicTask {
 public:
  PlanningTask(const core::robot::ArmModel& model, PlanningSetup setup,
               const PlanningRequestTopic& planning_request, GraspChoiceTopic& grasp_choice,
               GraspResultTopic& grasp_result, PlanResultTopic& plan_result);
  ~PlanningTask() override;

  void step(const core::runtime::Tick& tick) override;

 private:
  struct Planning;  // FCL world, checker, planner (planners/ types stay in the .cpp)
  void finish_grasp(const core::runtime::Tick& tick);
  void finish_plan(const core::runtime::Tick& tick, bool solved);

  const core::robot::ArmModel& model_;
  PlanningSetup setup_;
  core::runtime::LatestReader<core::runtime::PlanningRequestMsg> planning_request_;
  core::runtime::LatestWriter<core::runtime::GraspChoiceMsg> grasp_choice_;
  core::runtime::LatestWriter<core::runtime::GraspResultMsg> grasp_result_;
  core::runtime::LatestWriter<core::runtime::PlanResultMsg> plan_result_;
  std::unique_ptr<Planning> planning_;  // first: the clearance uses its arm model and frames
  std::unique_ptr<planners::grasp::SceneClearance> clearance_;
  std::unique_ptr<planners::grasp::GraspSelector> selector_;

  core::runtime::PlanningRequestMsg request_{};
  bool busy_ = false;
  std::uint32_t slices_ = 0;
  core::robot::Joints q_current_ = core::robot::Joints::Zero();
};

}  // namespace labmm::firmware
