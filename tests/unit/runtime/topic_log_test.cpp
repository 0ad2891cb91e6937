// The run hash (TopicLog): publication order, visible frames, values and topics all change it;
// padding bytes never do; the per-topic mode is independent of cross-topic interleaving; the
// field lists cover every message.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <new>
#include <set>
#include <string>

#include "labmm/core/runtime/latest.hpp"
#include "labmm/core/runtime/latest_writer.hpp"
#include "labmm/core/runtime/messages/message_fields.hpp"
#include "labmm/core/runtime/ring.hpp"
#include "labmm/core/runtime/topic_log.hpp"
#include "labmm/test/test_options.hpp"

namespace rt = labmm::core::runtime;

namespace {

struct Wired {
  explicit Wired(rt::TopicLogMode mode = rt::TopicLogMode::kOrdered) : log(mode) {
    log.attach(a);
    log.attach(b);
    log.attach(ring);
  }
  rt::TopicLog log;
  rt::Latest<rt::BaseCommandMsg> a{"a"};
  rt::Latest<rt::GripperCommandMsg> b{"b"};
  rt::Ring<std::uint32_t, 8> ring{"ring"};
};

rt::BaseCommandMsg cmd(double vx) {
  rt::BaseCommandMsg m;
  m.stamp_ns = 5;
  m.vx_mps = vx;
  return m;
}

}  // namespace

TEST(TopicLog, SameSequenceSameHashAndHexIs16Digits) {
  Wired x, y;
  for (Wired* w : {&x, &y}) {
    w->a.publish(cmd(0.1), 10);
    w->b.publish(rt::GripperCommandMsg{}, 10);
    ASSERT_TRUE(w->ring.try_push(7));
  }
  EXPECT_EQ(x.log.hash(), y.log.hash());
  EXPECT_EQ(x.log.messages(), 3U);
  EXPECT_EQ(x.log.hex().size(), 16U);
  EXPECT_EQ(rt::TopicLog::to_hex(0x0123456789abcdefULL), "0123456789abcdef");
}

TEST(TopicLog, TwoOrdersOfTheSameMessagesGiveDifferentHashes) {
  Wired x, y;
  x.a.publish(cmd(0.1), 10);
  x.b.publish(rt::GripperCommandMsg{}, 10);
  y.b.publish(rt::GripperCommandMsg{}, 10);
  y.a.publish(cmd(0.1), 10);
  EXPECT_NE(x.log.hash(), y.log.hash());
  // Within one topic too.
  Wired p, q;
  p.a.publish(cmd(0.1), 10);
  p.a.publish(cmd(0.2), 20);
  q.a.publish(cmd(0.2), 10);
  q.a.publish(cmd(0.1), 20);
  EXPECT_NE(p.log.hash(), q.log.hash());
}

TEST(TopicLog, ValueVisibleFrameAndTopicEachChangeTheHash) {
  std::set<std::uint64_t> seen;
  auto run = [&](double vx, std::uint64_t frame, bool on_b) {
    Wired w;
    if (on_b) {
      rt::GripperCommandMsg g;
      g.opening_m = vx;
      w.b.publish(g, frame);
    } else {
      w.a.publish(cmd(vx), frame);
    }
    return w.log.hash();
  };
  seen.insert(run(0.1, 10, false));
  seen.insert(run(0.1, 12, false));
  seen.insert(run(0.3, 10, false));
  seen.insert(run(0.1, 10, true));
  seen.insert(Wired().log.hash());  // nothing published
  EXPECT_EQ(seen.size(), 5U);
}

TEST(TopicLog, PaddingBytesNeverReachTheHash) {
  // GripperCommandMsg has 7 padding bytes after `kind`. Two copies with the same fields and
  // different padding garbage hash the same.
  static_assert(!std::has_unique_object_representations_v<rt::GripperCommandMsg>);
  alignas(rt::GripperCommandMsg) unsigned char raw1[sizeof(rt::GripperCommandMsg)];
  alignas(rt::GripperCommandMsg) unsigned char raw2[sizeof(rt::GripperCommandMsg)];
  std::memset(raw1, 0x00, sizeof raw1);
  std::memset(raw2, 0xA5, sizeof raw2);
  auto* m1 = new (raw1) rt::GripperCommandMsg;
  auto* m2 = new (raw2) rt::GripperCommandMsg;
  for (auto* m : {m1, m2}) {
    m->stamp_ns = 1;
    m->kind = rt::GripperCommandKind::kMove;
    m->opening_m = 0.02;
    m->speed_mps = 0.1;
    m->force_n = 40.0;
  }
  ASSERT_NE(std::memcmp(raw1, raw2, sizeof raw1), 0);  // the padding does differ
  Wired x, y;
  x.b.publish(*m1, 3);
  y.b.publish(*m2, 3);
  EXPECT_EQ(x.log.hash(), y.log.hash());
}

TEST(TopicLog, PerTopicModeIgnoresCrossTopicInterleavingButNotPerTopicOrder) {
  Wired x(rt::TopicLogMode::kPerTopic), y(rt::TopicLogMode::kPerTopic);
  x.a.publish(cmd(0.1), 10);
  x.b.publish(rt::GripperCommandMsg{}, 10);
  y.b.publish(rt::GripperCommandMsg{}, 10);
  y.a.publish(cmd(0.1), 10);
  EXPECT_EQ(x.log.hash(), y.log.hash());
  x.a.publish(cmd(0.2), 20);
  x.a.publish(cmd(0.3), 30);
  y.a.publish(cmd(0.3), 20);
  y.a.publish(cmd(0.2), 30);
  EXPECT_NE(x.log.hash(), y.log.hash());
  EXPECT_EQ(x.log.topic_messages(0), 3U);
}

TEST(TopicLog, RandomSequencesCollideOnlyWhenEqual) {
  // Seeded random publication sequences: equal sequences hash equal, different ones differ.
  const std::uint64_t cases = labmm::test::case_count(300);
  std::uint64_t s = labmm::test::seed();
  auto next = [&] { return s = rt::mix64(s + 0x9E3779B97F4A7C15ull); };
  std::set<std::uint64_t> hashes;
  for (std::uint64_t c = 0; c < cases; ++c) {
    Wired w, twin;
    const int n = 1 + static_cast<int>(next() % 20);
    for (int i = 0; i < n; ++i) {
      const std::uint64_t r = next();
      for (Wired* t : {&w, &twin}) {
        if (r & 1U) {
          t->a.publish(cmd(static_cast<double>(r >> 40)), r >> 60);
        } else {
          t->ring.try_push(static_cast<std::uint32_t>(r >> 32));  // a full ring records nothing
        }
      }
    }
    ASSERT_EQ(w.log.hash(), twin.log.hash());
    hashes.insert(w.log.hash());
  }
  EXPECT_GT(hashes.size(), cases * 9 / 10);  // distinct sequences (a few may repeat by chance)
}

TEST(TopicLog, AttachingTwiceOrBeyondCapacityIsAWiringError) {
  rt::TopicLog log;
  rt::Latest<rt::BaseCommandMsg> a{"a"};
  log.attach(a);
  EXPECT_THROW(log.attach(a), rt::WiringError);
  rt::TopicLog other;
  EXPECT_THROW(other.attach(a), rt::WiringError);
}

// Every field list, walked with a layout visitor: consecutive fields in increasing address order
// and no gap that a forgotten field could have filled (gap < the next field's alignment), and the
// end within the struct's tail padding.
namespace {
struct LayoutWalker {
  const unsigned char* base;
  std::size_t end = 0;
  bool ordered = true;
  bool tight = true;
  template <typename U>
  void operator()(const U& v) {
    const auto off = static_cast<std::size_t>(reinterpret_cast<const unsigned char*>(&v) - base);
    if (off < end) ordered = false;
    if (off > end && off - end >= alignof(U)) tight = false;
    end = off + sizeof(U);
  }
};
template <typename T>
void expect_complete(const char* name) {
  T m{};
  LayoutWalker w{reinterpret_cast<const unsigned char*>(&m)};
  rt::visit_fields(m, w);
  EXPECT_TRUE(w.ordered) << name;
  EXPECT_TRUE(w.tight) << name << ": a gap in the field list";
  EXPECT_LT(sizeof(T) - w.end, alignof(T)) << name << ": fields missing at the end";
}
}  // namespace

TEST(TopicLog, FieldListsCoverEveryMessage) {
  expect_complete<rt::ArmStateMsg>("ArmStateMsg");
  expect_complete<rt::ArmSetpointMsg>("ArmSetpointMsg");
  expect_complete<rt::ArmEventMsg>("ArmEventMsg");
  expect_complete<rt::ArmEventsMsg>("ArmEventsMsg");
  expect_complete<rt::BaseCommandMsg>("BaseCommandMsg");
  expect_complete<rt::BaseSafetyMsg>("BaseSafetyMsg");
  expect_complete<rt::BaseStateMsg>("BaseStateMsg");
  expect_complete<rt::BaseOdometryMsg>("BaseOdometryMsg");
  expect_complete<rt::GraspChoiceMsg>("GraspChoiceMsg");
  expect_complete<rt::GripperStatusMsg>("GripperStatusMsg");
  expect_complete<rt::GripperCommandMsg>("GripperCommandMsg");
  expect_complete<rt::ObjectPoseMsg>("ObjectPoseMsg");
  expect_complete<rt::TaskStatsEntry>("TaskStatsEntry");
  expect_complete<rt::ExecStatsMsg>("ExecStatsMsg");
  expect_complete<rt::MissionEventMsg>("MissionEventMsg");
  expect_complete<rt::MissionStatusMsg>("MissionStatusMsg");
  expect_complete<rt::ArmCommandMsg>("ArmCommandMsg");
  expect_complete<rt::ArmProgressMsg>("ArmProgressMsg");
  expect_complete<rt::ObjectInBaseMsg>("ObjectInBaseMsg");
  expect_complete<rt::PlanningRequestMsg>("PlanningRequestMsg");
  expect_complete<rt::PlanResultMsg>("PlanResultMsg");
  expect_complete<rt::GraspResultMsg>("GraspResultMsg");
  expect_complete<rt::BaseGoalMsg>("BaseGoalMsg");
  expect_complete<rt::BaseNavStatusMsg>("BaseNavStatusMsg");
  expect_complete<rt::OperatorMsg>("OperatorMsg");
}
