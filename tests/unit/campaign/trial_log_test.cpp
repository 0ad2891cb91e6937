// trials.jsonl: records round-trip, a torn last line is ignored and cut before the next append,
// damage elsewhere is an error naming the line, and a second campaign cannot open a locked log.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <vector>

#include "campaign/trial_log.hpp"
#include "campaign/trial_set.hpp"

namespace {

using namespace labmm::firmware::campaign;
namespace fs = std::filesystem;

TrialRecord failed_record(std::uint64_t i) {
  TrialRecord r;
  r.trial = i;
  r.campaign_seed = 9;
  r.trial_seed = trial_seed(9, i);
  r.scenario = "default";
  r.reason = "exit code 1: boom";
  r.wall_time_s = 0.5;
  return r;
}

TrialRecord ok_record(std::uint64_t i) {
  TrialRecord r = failed_record(i);
  r.ok = true;
  r.reason.clear();
  std::string err;
  const std::string doc =
      R"({"hash":"00000000000000aa","seed":)" + std::to_string(r.trial_seed) +
      R"(,"outcome":"success","grasp_success":true,"sim_time_s":3.0,"perception":{"frames":3,)"
      R"("true_positives":2,"false_positives":0,"false_negatives":1,"true_negatives":0,)"
      R"("tracking_frames":2,"tracking_ok_frames":2,"pose_error_mm":[0.5,0.7],)"
      R"("latency_ms":[1.0,2.0,3.0]}})";
  r.result = *parse_sim_result(doc, r.trial_seed, err);
  return r;
}

class TrialLogTest : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/labmm_trial_log_XXXXXX";
    ASSERT_NE(::mkdtemp(tmpl), nullptr);
    dir_ = tmpl;
    path_ = (dir_ / "trials.jsonl").string();
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string text() const {
    std::ifstream in(path_);
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }
  fs::path dir_;
  std::string path_;
};

TEST_F(TrialLogTest, RecordsRoundTrip) {
  {
    TrialLog log(path_);
    EXPECT_TRUE(log.contents().records.empty());
    log.append(ok_record(0));
    log.append(failed_record(1));
  }
  const auto c = read_trial_log(path_);
  ASSERT_EQ(c.records.size(), 2u);
  EXPECT_FALSE(c.torn_tail);
  EXPECT_TRUE(c.records[0].ok);
  EXPECT_EQ(c.records[0].result["hash"], "00000000000000aa");
  EXPECT_FALSE(c.records[1].ok);
  EXPECT_EQ(c.records[1].reason, "exit code 1: boom");
  EXPECT_TRUE(c.records[0].same_trial_result(ok_record(0)));
  EXPECT_FALSE(c.records[0].same_trial_result(failed_record(0)));
}

TEST_F(TrialLogTest, ATornLastLineIsIgnoredAndCutBeforeTheNextAppend) {
  const std::string whole = ok_record(0).to_json().dump() + "\n";
  const std::string half = failed_record(1).to_json().dump().substr(0, 30);
  std::ofstream(path_) << whole << half;
  {
    TrialLog log(path_);
    EXPECT_TRUE(log.contents().torn_tail);
    EXPECT_EQ(log.contents().records.size(), 1u);
    EXPECT_EQ(text(), whole);  // cut at once, so the next line starts on a line of its own
    log.append(failed_record(1));
  }
  const auto c = read_trial_log(path_);
  EXPECT_FALSE(c.torn_tail);
  ASSERT_EQ(c.records.size(), 2u);
  EXPECT_EQ(c.records[1].trial, 1u);
}

TEST_F(TrialLogTest, DamageBeforeTheLastLineIsAnErrorNamingTheLine) {
  std::ofstream(path_) << ok_record(0).to_json().dump() << "\n{not json\n"
                       << ok_record(2).to_json().dump() << "\n";
  try {
    read_trial_log(path_);
    FAIL() << "no error";
  } catch (const TrialLogError& e) {
    EXPECT_NE(std::string(e.what()).find("trials.jsonl:2"), std::string::npos) << e.what();
  }
  // A record whose result lacks a key the summary needs is damage too.
  auto j = ok_record(0).to_json();
  j["result"]["perception"].erase("latency_ms");
  std::ofstream(path_, std::ios::trunc) << j.dump() << "\n"
                                        << ok_record(1).to_json().dump() << "\n";
  try {
    read_trial_log(path_);
    FAIL() << "no error";
  } catch (const TrialLogError& e) {
    EXPECT_NE(std::string(e.what()).find("perception.latency_ms"), std::string::npos) << e.what();
  }
}

// Only a line without its newline is torn (append() writes line and newline in one write()):
// a whole last line that is not a valid record is damage, named file:line, in read_trial_log
// (merge) and in TrialLog (resume) alike, and so is a seed that does not match its index.
TEST_F(TrialLogTest, AWholeInvalidLastLineIsAnErrorNotATornTail) {
  const std::string first = ok_record(0).to_json().dump() + "\n";
  auto missing = failed_record(1).to_json();
  missing.erase("wall_time_s");
  auto wrong_seed = failed_record(1).to_json();
  wrong_seed["trial_seed"] = trial_seed(9, 1) + 1;
  auto huge_index = failed_record(1).to_json();
  huge_index["trial"] = std::numeric_limits<std::uint64_t>::max();
  struct Case {
    std::string name;
    std::string text;
    std::string says;
  };
  const std::vector<Case> cases = {
      {"missing field", first + missing.dump() + "\n", "wall_time_s"},
      {"wrong seed", first + wrong_seed.dump() + "\n", "has trial_seed"},
      {"index that is not the seed's", first + huge_index.dump() + "\n", "has trial_seed"},
      {"wrong seed, not last", wrong_seed.dump() + "\n" + first, "has trial_seed"},
      {"not JSON", first + "{\"trial\": 1,\n", "not JSON"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    std::ofstream(path_, std::ios::trunc) << c.text;
    const std::string line = c.name == "wrong seed, not last" ? ":1: " : ":2: ";
    for (int reader = 0; reader < 2; ++reader) {
      try {
        if (reader == 0) {
          read_trial_log(path_);
        } else {
          TrialLog log(path_);
        }
        ADD_FAILURE() << "accepted (reader " << reader << ")";
      } catch (const TrialLogError& e) {
        const std::string msg = e.what();
        EXPECT_NE(msg.find("trials.jsonl" + line), std::string::npos) << msg;
        EXPECT_NE(msg.find(c.says), std::string::npos) << msg;
      }
    }
    EXPECT_EQ(text(), c.text);  // nothing was cut
  }
}

TEST_F(TrialLogTest, ASecondCampaignCannotOpenALockedLog) {
  TrialLog first(path_);
  EXPECT_THROW(TrialLog second(path_), TrialLogError);
}

TEST_F(TrialLogTest, SimResultsAreCheckedKeyByKey) {
  std::string err;
  EXPECT_FALSE(parse_sim_result("not json", 1, err));
  EXPECT_NE(err.find("not one JSON object"), std::string::npos);
  EXPECT_FALSE(parse_sim_result(R"({"hash":"x","seed":2})", 1, err));
  EXPECT_NE(err.find("outcome"), std::string::npos) << err;
  auto doc = ok_record(0).result;
  EXPECT_FALSE(parse_sim_result(doc.dump(), doc["seed"].get<std::uint64_t>() + 1, err));
  EXPECT_NE(err.find("answered seed"), std::string::npos) << err;
  doc["perception"]["tracking_ok_frames"] = 5;
  EXPECT_FALSE(parse_sim_result(doc.dump(), doc["seed"].get<std::uint64_t>(), err));
  EXPECT_NE(err.find("tracking_ok_frames"), std::string::npos) << err;
}

}  // namespace
