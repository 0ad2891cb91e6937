// TopicTable and TopicSet: a table that breaks a rule is refused with a message naming the
// topic (no writer, no reader, a writer or reader outside the task table, a task reading its own
// output, ids out of order, a name twice), a task taking a side the table does not list is
// refused, and a row whose side nobody takes is refused when the wiring ends. A good table
// creates its topics, attaches the hashed rows to the run hash in id order and leaves out the
// others.
#include <gtest/gtest.h>

#include <string>
#include <tuple>
#include <vector>

#include "labmm/core/runtime/latest_writer.hpp"
#include "labmm/core/runtime/task_table.hpp"
#include "labmm/core/runtime/topic_set.hpp"
#include "labmm/core/runtime/topic_table.hpp"
#include "labmm/core/runtime/wiring_error.hpp"

namespace rt = labmm::core::runtime;

namespace {
using P = rt::OverrunPolicy;
constexpr std::uint16_t kProducer = 0;
constexpr std::uint16_t kConsumer = 1;
constexpr std::uint16_t kOutside = rt::kOutsideExecutive;

const rt::TaskTable& tasks() {
  static const std::vector<rt::TaskSpec> specs = {
      {kProducer, "producer", 2000, 200, 20, 0, P::kCount},
      {kConsumer, "consumer", 4000, 200, 10, 0, P::kCount}};
  static const rt::TaskTable table(specs, 2000, 1);
  return table;
}

struct Sample {
  std::uint64_t value = 0;
};

std::vector<rt::TopicSpec> good_table() {
  return {{0, "samples", kProducer, rt::readers(kConsumer), rt::kHashed},
          {1, "requests", kOutside, rt::readers(kProducer, kOutside), rt::kHashed},
          {2, "debug", kConsumer, rt::readers(kOutside), rt::kNotHashed}};
}

std::string error_of(const std::vector<rt::TopicSpec>& t) {
  try {
    rt::TopicTable table(t, tasks());
  } catch (const rt::WiringError& e) {
    return e.what();
  }
  return "";
}

void expect_contains(const std::string& what, const std::string& part) {
  EXPECT_NE(what.find(part), std::string::npos) << "'" << part << "' not in: " << what;
}

constexpr auto kRows =
    std::tuple{rt::TopicRow<Sample>{0, "samples", kProducer, rt::readers(kConsumer), rt::kHashed},
               rt::TopicRow<Sample>{1, "requests", kOutside, rt::readers(kProducer), rt::kHashed},
               rt::TopicRow<Sample>{2, "debug", kConsumer, rt::readers(kOutside), rt::kNotHashed}};
using Topics = rt::TopicSet<std::remove_const_t<decltype(kRows)>>;
}  // namespace

TEST(TopicTable, AGoodTableIsAccepted) {
  EXPECT_EQ(error_of(good_table()), "");
  const rt::TopicTable table(good_table(), tasks());
  const std::string d = table.describe();
  expect_contains(d, "samples: producer -> consumer (hashed)");
  expect_contains(d, "requests: outside -> producer outside (hashed)");
  expect_contains(d, "debug: consumer -> outside\n");
}

TEST(TopicTable, EachBrokenRuleIsRefusedNamingTheTopic) {
  auto t = good_table();
  t[0].writer = rt::kNoWriter;
  expect_contains(error_of(t), "topic 'samples' has no writer");

  t = good_table();
  t[0].readers = 0;
  expect_contains(error_of(t), "topic 'samples' has no reader");

  t = good_table();
  t[2].writer = 7;  // no task 7
  expect_contains(error_of(t), "topic 'debug' names writer task id 7");

  t = good_table();
  t[0].readers = rt::readers(kConsumer, std::uint16_t{5});  // no task 5
  expect_contains(error_of(t), "topic 'samples' names a reader that is not a task");
  t[0].readers = rt::readers(kConsumer, std::uint16_t{200});  // no id that large
  expect_contains(error_of(t), "topic 'samples' names a reader that is not a task");

  t = good_table();
  t[0].readers = rt::readers(kConsumer, kProducer);
  expect_contains(error_of(t), "topic 'samples' is read by its own writer 'producer'");

  t = good_table();
  t[1].id = 2;
  expect_contains(error_of(t), "topic 'requests' has id 2 in row 1");

  t = good_table();
  t[2].name = "samples";
  expect_contains(error_of(t), "topic 'samples' is listed twice");
}

TEST(TopicTable, ASideTheTableDoesNotListIsRefused) {
  rt::TopicTable table(good_table(), tasks());
  try {
    table.claim_writer(0, kConsumer);
    FAIL() << "a second writer was accepted";
  } catch (const rt::WiringError& e) {
    expect_contains(e.what(), "topic 'samples' is written by 'producer' in the table; 'consumer'");
  }
  try {
    table.claim_reader(2, kProducer);
    FAIL() << "an unlisted reader was accepted";
  } catch (const rt::WiringError& e) {
    expect_contains(e.what(), "topic 'debug' does not list 'producer' among its readers");
  }
  table.claim_writer(0, kProducer);
  EXPECT_THROW(table.claim_writer(0, kProducer), rt::WiringError);  // exactly one writer
}

TEST(TopicSet, CreatesTheTopicsAndHashesOnlyTheHashedRows) {
  Topics topics(kRows, tasks());
  rt::LatestWriter<Sample> samples(topics.out<0>(kProducer), "producer");
  rt::LatestWriter<Sample> requests(topics.out<1>(kOutside), "operator");
  rt::LatestWriter<Sample> debug(topics.out<2>(kConsumer), "consumer");
  const auto& in_samples = topics.in<0>(kConsumer);
  const auto& in_requests = topics.in<1>(kProducer);
  const auto& in_debug = topics.in<2>(kOutside);
  EXPECT_STREQ(in_samples.name(), "samples");
  EXPECT_STREQ(in_requests.name(), "requests");
  EXPECT_STREQ(in_debug.name(), "debug");
  topics.check_complete();

  rt::TopicLog log;
  topics.attach_hashed(log);
  ASSERT_EQ(log.topic_count(), 2U);
  EXPECT_STREQ(log.topic_name(0), "samples");
  EXPECT_STREQ(log.topic_name(1), "requests");
  const std::uint64_t before = log.hash();
  debug.publish_now(Sample{3});
  EXPECT_EQ(log.hash(), before);  // not in the run hash
  samples.publish_now(Sample{3});
  EXPECT_NE(log.hash(), before);
}

TEST(TopicSet, ARowNobodyTakesIsRefusedWhenTheWiringEnds) {
  Topics topics(kRows, tasks());
  rt::LatestWriter<Sample> samples(topics.out<0>(kProducer), "producer");
  rt::LatestWriter<Sample> requests(topics.out<1>(kOutside), "operator");
  rt::LatestWriter<Sample> debug(topics.out<2>(kConsumer), "consumer");
  static_cast<void>(topics.in<1>(kProducer));
  static_cast<void>(topics.in<2>(kOutside));
  try {  // nobody took the consumer's side of samples
    topics.check_complete();
    FAIL() << "an untaken reader side was accepted";
  } catch (const rt::WiringError& e) {
    expect_contains(e.what(), "topic 'samples' lists reader 'consumer', which never reads it");
  }
}

TEST(TopicSet, AWriterClaimingUnderAnotherNameIsRefused) {
  Topics topics(kRows, tasks());
  rt::LatestWriter<Sample> samples(topics.out<0>(kProducer), "consumer");  // the wrong task
  rt::LatestWriter<Sample> requests(topics.out<1>(kOutside), "operator");
  rt::LatestWriter<Sample> debug(topics.out<2>(kConsumer), "consumer");
  static_cast<void>(topics.in<0>(kConsumer));
  static_cast<void>(topics.in<1>(kProducer));
  static_cast<void>(topics.in<2>(kOutside));
  try {
    topics.check_complete();
    FAIL() << "a writer under another task's name was accepted";
  } catch (const rt::WiringError& e) {
    expect_contains(e.what(),
                    "topic 'samples' is written by 'consumer' but the table names 'producer'");
  }
}
