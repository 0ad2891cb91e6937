// The mission's topic table against its task table: it passes every rule (one writer, a reader,
// no task reading its own output), and it holds the dataflow that used to be missing — the
// mission writes base_safety and reads base_state and arm_events. A copy with a row broken is
// refused naming that topic.
#include <gtest/gtest.h>

#include <string>

#include "labmm/core/runtime/task_table.hpp"
#include "labmm/core/runtime/topic_table.hpp"
#include "labmm/core/runtime/wiring_error.hpp"
#include "wiring/mission_task_table.hpp"
#include "wiring/mission_topic_table.hpp"

namespace rt = labmm::core::runtime;
namespace fw = labmm::firmware;

namespace {
const rt::TaskTable& tasks() {
  static const rt::TaskTable t(fw::mission_task_table(), fw::kMissionBaseFrameUs,
                               fw::kMissionCores);
  return t;
}
}  // namespace

TEST(MissionTopicTable, PassesItsChecksAndHoldsTheWholeDataflow) {
  const auto specs = rt::topic_specs(fw::mission_topics::kRows);
  const rt::TopicTable table(specs, tasks());
  EXPECT_EQ(table.size(), static_cast<std::size_t>(fw::kMissionTopicCount));
  const std::string d = table.describe();
  std::fprintf(stderr, "%s", d.c_str());
  EXPECT_NE(d.find("base_safety: mission -> wheels (hashed)"), std::string::npos) << d;
  EXPECT_NE(d.find("base_state: wheels -> mission (hashed)"), std::string::npos) << d;
  EXPECT_NE(d.find("arm_events: arm -> mission (hashed)"), std::string::npos) << d;
  EXPECT_NE(d.find("operator: outside -> mission (hashed)"), std::string::npos) << d;
}

TEST(MissionTopicTable, ABrokenRowIsRefusedNamingItsTopic) {
  auto specs = rt::topic_specs(fw::mission_topics::kRows);
  specs[fw::kBaseStateTopic].readers = 0;  // the state nobody reads, as the mission had it
  try {
    rt::TopicTable table(specs, tasks());
    FAIL() << "a topic without a reader was accepted";
  } catch (const rt::WiringError& e) {
    EXPECT_NE(std::string(e.what()).find("topic 'base_state' has no reader"), std::string::npos)
        << e.what();
  }
  specs = rt::topic_specs(fw::mission_topics::kRows);
  specs[fw::kBaseSafetyTopic].writer = rt::kNoWriter;  // the e-stop nobody drives
  try {
    rt::TopicTable table(specs, tasks());
    FAIL() << "a topic without a writer was accepted";
  } catch (const rt::WiringError& e) {
    EXPECT_NE(std::string(e.what()).find("topic 'base_safety' has no writer"), std::string::npos)
        << e.what();
  }
}

TEST(MissionTaskTable, EachRowBindsItsTaskObject) {
  struct Dummy : rt::CyclicTask {
    void step(const rt::Tick&) override {}
  };
  Dummy arm, can_rx, nav, wheels, gripper, perception, planning, mission;
  const fw::MissionTaskRows rows = fw::mission_task_rows(
      {&arm, &can_rx, &nav, &wheels, &gripper, &perception, &planning, &mission});
  for (std::size_t i = 0; i < rows.size(); ++i) EXPECT_EQ(rows[i].spec.id, i);
  EXPECT_EQ(rows[fw::kMissionArmTask].task, &arm);
  EXPECT_EQ(rows[fw::kMissionArmTask].spec.name, "arm");
  EXPECT_EQ(rows[fw::kMissionWheelsTask].task, &wheels);
  EXPECT_EQ(rows[fw::kMissionWheelsTask].spec.name, "wheels");
  EXPECT_EQ(rows[fw::kMissionMissionTask].task, &mission);
  EXPECT_EQ(rows[fw::kMissionMissionTask].spec.name, "mission");
}
