#pragma once
// The mission's topic table: every topic of the mission, its message type, its one writer task,
// its reader tasks and whether it is in the run hash — the dataflow as data, beside the task
// table (mission_task_table.hpp). MissionSystem creates the topics from it (core/runtime
// TopicSet), hands each task only the sides listed here, and attaches the hashed rows to the
// run hash in id order; a row that breaks a rule (no writer, no reader, a side nobody takes, a
// task taking a side not listed) is refused when the system is wired, naming the topic.
// "outside" is no task: the operator's input (MissionSystem::request_abort and the e-stop), and
// the run's report and scorer (the *_topic() accessors).
#include <cstdint>
#include <tuple>
#include <type_traits>

#include "labmm/core/runtime/messages/arm_msgs.hpp"
#include "labmm/core/runtime/messages/base_msgs.hpp"
#include "labmm/core/runtime/messages/grasp_msgs.hpp"
#include "labmm/core/runtime/messages/gripper_msgs.hpp"
#include "labmm/core/runtime/messages/mission_msgs.hpp"
#include "labmm/core/runtime/messages/perception_msgs.hpp"
#include "labmm/core/runtime/topic_set.hpp"
#include "wiring/mission_task_table.hpp"

namespace labmm::firmware {

// Topic ids: dense, in the table's order (which is also the run hash's).
enum MissionTopicId : std::uint16_t {
  kArmStateTopic = 0,
  kArmCommandTopic,
  kArmProgressTopic,
  kBaseCommandTopic,
  kBaseSafetyTopic,
  kBaseStateTopic,
  kBaseOdometryTopic,
  kBaseGoalTopic,
  kBaseNavTopic,
  kGripperCommandTopic,
  kGripperStatusTopic,
  kObjectPoseTopic,
  kObjectInBaseTopic,
  kPlanningRequestTopic,
  kGraspChoiceTopic,
  kGraspResultTopic,
  kPlanResultTopic,
  kOperatorTopic,
  kMissionStatusTopic,
  kArmEventsTopic,
  kMissionTopicCount,
};

namespace mission_topics {
namespace rt = core::runtime;
using rt::kHashed;
using rt::readers;
using rt::TopicRow;
inline constexpr std::uint16_t kOutside = rt::kOutsideExecutive;
inline constexpr std::uint16_t kArm = kMissionArmTask;
inline constexpr std::uint16_t kNavigator = kMissionNavigatorTask;
inline constexpr std::uint16_t kWheels = kMissionWheelsTask;
inline constexpr std::uint16_t kGripper = kMissionGripperTask;
inline constexpr std::uint16_t kPerception = kMissionPerceptionTask;
inline constexpr std::uint16_t kPlanning = kMissionPlanningTask;
inline constexpr std::uint16_t kMission = kMissionMissionTask;

// clang-format off
// message type, id, name, writer, readers, in the run hash.
inline constexpr auto kRows = std::tuple{
  TopicRow<rt::ArmStateMsg>        {kArmStateTopic,        "arm_state",        kArm,        readers(kPerception, kMission, kOutside), kHashed},
  TopicRow<rt::ArmCommandMsg>      {kArmCommandTopic,      "arm_command",      kMission,    readers(kArm),                            kHashed},
  TopicRow<rt::ArmProgressMsg>     {kArmProgressTopic,     "arm_progress",     kArm,        readers(kMission, kOutside),              kHashed},
  TopicRow<rt::BaseCommandMsg>     {kBaseCommandTopic,     "base_command",     kNavigator,  readers(kWheels),                         kHashed},
  TopicRow<rt::BaseSafetyMsg>      {kBaseSafetyTopic,      "base_safety",      kMission,    readers(kWheels),                         kHashed},
  TopicRow<rt::BaseStateMsg>       {kBaseStateTopic,       "base_state",       kWheels,     readers(kMission),                        kHashed},
  TopicRow<rt::BaseOdometryMsg>    {kBaseOdometryTopic,    "base_odometry",    kWheels,     readers(kNavigator),                      kHashed},
  TopicRow<rt::BaseGoalMsg>        {kBaseGoalTopic,        "base_goal",        kMission,    readers(kNavigator),                      kHashed},
  TopicRow<rt::BaseNavStatusMsg>   {kBaseNavTopic,         "base_nav",         kNavigator,  readers(kMission),                        kHashed},
  TopicRow<rt::GripperCommandMsg>  {kGripperCommandTopic,  "gripper_command",  kMission,    readers(kGripper),                        kHashed},
  TopicRow<rt::GripperStatusMsg>   {kGripperStatusTopic,   "gripper_status",   kGripper,    readers(kMission, kOutside),              kHashed},
  TopicRow<rt::ObjectPoseMsg>      {kObjectPoseTopic,      "object_pose",      kPerception, readers(kOutside),                        kHashed},
  TopicRow<rt::ObjectInBaseMsg>    {kObjectInBaseTopic,    "object_in_base",   kPerception, readers(kMission),                        kHashed},
  TopicRow<rt::PlanningRequestMsg> {kPlanningRequestTopic, "planning_request", kMission,    readers(kPlanning),                       kHashed},
  TopicRow<rt::GraspChoiceMsg>     {kGraspChoiceTopic,     "grasp_choice",     kPlanning,   readers(kMission),                        kHashed},
  TopicRow<rt::GraspResultMsg>     {kGraspResultTopic,     "grasp_result",     kPlanning,   readers(kMission),                        kHashed},
  TopicRow<rt::PlanResultMsg>      {kPlanResultTopic,      "plan_result",      kPlanning,   readers(kMission),                        kHashed},
  TopicRow<rt::OperatorMsg>        {kOperatorTopic,        "operator",         kOutside,    readers(kMission),                        kHashed},
  TopicRow<rt::MissionStatusMsg>   {kMissionStatusTopic,   "mission_status",   kMission,    readers(kPerception, kOutside),           kHashed},
  TopicRow<rt::ArmEventsMsg>       {kArmEventsTopic,       "arm_events",       kArm,        readers(kMission),                        kHashed},
};
// clang-format on
}  // namespace mission_topics

using MissionTopics = core::runtime::TopicSet<std::remove_const_t<decltype(mission_topics::kRows)>>;
static_assert(MissionTopics::kCount == kMissionTopicCount, "a row per topic id");

}  // namespace labmm::firmware
