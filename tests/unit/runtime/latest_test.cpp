// Latest<T>: generations, updated() and lost counts, LET stamps and history, the single-writer
// check, and a writer against two readers hammering it (run under TSan in the sanitizer tree).
#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cstdint>
#include <thread>

#include "labmm/core/runtime/latest.hpp"
#include "labmm/core/runtime/latest_reader.hpp"
#include "labmm/core/runtime/latest_writer.hpp"
#include "labmm/test/test_options.hpp"

namespace rt = labmm::core::runtime;

namespace {
struct Sample {
  std::uint64_t seq = 0;
  std::array<double, 5> q{};  // 48 bytes: a seqlock copy of several words
};
Sample make(std::uint64_t seq) {
  Sample s;
  s.seq = seq;
  for (std::size_t i = 0; i < s.q.size(); ++i) s.q[i] = static_cast<double>(seq * 7 + i);
  return s;
}
bool consistent(const Sample& s) {
  for (std::size_t i = 0; i < s.q.size(); ++i) {
    if (s.q[i] != static_cast<double>(s.seq * 7 + i)) return false;
  }
  return true;
}
rt::Tick tick_at(std::uint64_t frame) {
  rt::Tick t;
  t.frame = frame;
  return t;
}
}  // namespace

TEST(Latest, UpdateCopiesOnlyAValueNotSeenBefore) {
  rt::Latest<Sample> topic("gripper_command");
  rt::LatestWriter<Sample> writer(topic, "mission");
  rt::LatestReader<Sample> reader(topic);
  Sample s = make(99);
  EXPECT_FALSE(reader.update(s));  // nothing published
  EXPECT_EQ(s.seq, 99U);           // and out untouched

  writer.publish_now(make(1));
  ASSERT_TRUE(reader.update(s));
  EXPECT_EQ(s.seq, 1U);
  s = make(99);
  EXPECT_FALSE(reader.update(s));  // the same value again is not new
  EXPECT_EQ(s.seq, 99U);
  Sample again;
  EXPECT_TRUE(reader.read(again));  // read() still copies it
  EXPECT_FALSE(reader.update(s));   // and a read value counts as seen

  for (std::uint64_t i = 2; i <= 3; ++i) writer.publish_now(make(i));
  ASSERT_TRUE(reader.update(s));
  EXPECT_EQ(s.seq, 3U);
  EXPECT_EQ(reader.lost(), 1U);  // value 2 was never copied
  EXPECT_FALSE(reader.update(s));
}

TEST(Latest, UpdateAtATickWaitsUntilTheValueIsVisible) {
  rt::Latest<Sample> topic("object_in_base");
  rt::LatestWriter<Sample> writer(topic, "perception");
  rt::LatestReader<Sample> reader(topic);
  rt::Tick producer = tick_at(10);
  producer.period_frames = 5;  // visible from frame 15
  writer.publish(producer, make(1));
  Sample s = make(99);
  EXPECT_FALSE(reader.update(tick_at(12), s));  // published, not visible yet: not new
  EXPECT_EQ(s.seq, 99U);
  ASSERT_TRUE(reader.update(tick_at(15), s));
  EXPECT_EQ(s.seq, 1U);
  EXPECT_FALSE(reader.update(tick_at(16), s));  // seen
  producer = tick_at(15);
  producer.period_frames = 5;
  writer.publish(producer, make(2));            // visible from 20
  EXPECT_FALSE(reader.update(tick_at(19), s));  // only the old value is visible, and seen
  EXPECT_EQ(s.seq, 1U);
  ASSERT_TRUE(reader.update(tick_at(20), s));
  EXPECT_EQ(s.seq, 2U);
}

TEST(Latest, GenerationsUpdatedAndLost) {
  rt::Latest<Sample> topic("arm_state");
  rt::LatestWriter<Sample> writer(topic, "arm");
  rt::LatestReader<Sample> reader(topic);
  Sample s;
  EXPECT_EQ(topic.generation(), 0U);
  EXPECT_FALSE(reader.updated());
  EXPECT_FALSE(reader.read(s));

  writer.publish_now(make(1));
  EXPECT_TRUE(reader.updated());
  ASSERT_TRUE(reader.read(s));
  EXPECT_EQ(s.seq, 1U);
  EXPECT_EQ(reader.lost(), 0U);
  EXPECT_FALSE(reader.updated());

  for (std::uint64_t i = 2; i <= 5; ++i) writer.publish_now(make(i));
  EXPECT_EQ(topic.generation(), 5U);
  ASSERT_TRUE(reader.read(s));
  EXPECT_EQ(s.seq, 5U);
  EXPECT_EQ(reader.lost(), 3U);  // 2, 3 and 4 were never seen
  EXPECT_EQ(reader.generation(), 5U);
  ASSERT_TRUE(reader.read(s));  // re-reading the same value loses nothing
  EXPECT_EQ(reader.lost(), 0U);
  EXPECT_EQ(reader.total_lost(), 3U);
}

TEST(Latest, ReadAsOfFollowsStamps) {
  rt::Latest<Sample, 4> topic("pose");
  rt::LatestWriter<Sample, 4> writer(topic, "perception");
  rt::LatestReader<Sample, 4> reader(topic);
  rt::Tick t;
  t.period_frames = 5;
  for (std::uint64_t r = 0; r < 3; ++r) {  // released at frames 0, 5, 10: visible at 5, 10, 15
    t.frame = r * 5;
    writer.publish(t, make(r));
  }
  Sample s;
  EXPECT_FALSE(reader.read(tick_at(4), s));
  ASSERT_TRUE(reader.read(tick_at(5), s));
  EXPECT_EQ(s.seq, 0U);
  ASSERT_TRUE(reader.read(tick_at(14), s));
  EXPECT_EQ(s.seq, 1U);
  ASSERT_TRUE(reader.read(tick_at(1000), s));
  EXPECT_EQ(s.seq, 2U);
  EXPECT_EQ(reader.history_misses(), 0U);

  // Five more values all visible only from frame 100: the reader at frame 20 finds the history
  // (4 deep) full of values too new for it.
  t.frame = 95;
  for (std::uint64_t r = 3; r < 8; ++r) writer.publish(t, make(r));
  EXPECT_FALSE(reader.read(tick_at(20), s));
  EXPECT_EQ(reader.history_misses(), 1U);
}

TEST(Latest, SecondWriterRefused) {
  rt::Latest<Sample> topic("base_cmd");
  rt::LatestWriter<Sample> first(topic, "wheels");
  try {
    rt::LatestWriter<Sample> second(topic, "mission");
    FAIL() << "a second writer was accepted";
  } catch (const rt::WiringError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("base_cmd"), std::string::npos) << what;
    EXPECT_NE(what.find("wheels"), std::string::npos) << what;
    EXPECT_NE(what.find("mission"), std::string::npos) << what;
  }
}

TEST(Latest, WriterAgainstTwoReaders) {
  const std::uint64_t n = labmm::test::case_count(100000);
  static rt::Latest<Sample, 2> topic("hammer");
  std::atomic<bool> done{false};
  std::array<std::uint64_t, 2> torn{};
  std::array<std::uint64_t, 2> backwards{};
  std::array<std::atomic<std::uint64_t>, 2> reads{};
  auto read_loop = [&](std::size_t r) {
    rt::LatestReader<Sample, 2> reader(topic);
    std::uint64_t last = 0;
    Sample s;
    while (!done.load(std::memory_order_acquire)) {
      if (!reader.read(s)) continue;
      ++reads[r];
      if (!consistent(s) || s.seq + 1 != reader.generation()) ++torn[r];
      if (reader.generation() < last) ++backwards[r];
      last = reader.generation();
    }
  };
  std::thread r0(read_loop, 0);
  std::thread r1(read_loop, 1);
  topic.publish(make(0));
  // Both readers are copying before the writer runs flat out.
  while (reads[0].load() == 0 || reads[1].load() == 0) std::this_thread::yield();
  for (std::uint64_t i = 1; i < n; ++i) topic.publish(make(i));
  done.store(true, std::memory_order_release);
  r0.join();
  r1.join();
  EXPECT_EQ(topic.generation(), n);
  for (std::size_t r = 0; r < 2; ++r) {
    EXPECT_EQ(torn[r], 0U) << "reader " << r;
    EXPECT_EQ(backwards[r], 0U) << "reader " << r;
  }
  Sample last;
  ASSERT_TRUE(topic.read(last).generation == n);
  EXPECT_EQ(last.seq, n - 1);
}
