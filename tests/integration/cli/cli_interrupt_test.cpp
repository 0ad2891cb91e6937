// SIGINT and SIGTERM against the long-running commands: each stops within a few seconds, writes
// its partial result ("interrupted": true; sim's outcome "interrupted"), with --json as exactly one
// JSON document, and then ends by the signal it got (so a campaign or a scheduler sees an
// interrupted process). Before, sim, exec-demo, workspace and gripper died of the signal with
// nothing written.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <string>
#include <vector>

#include "labmm_cli.hpp"

namespace {

using labmm::test::cli::Labmm;
using labmm::test::cli::one_document;
using labmm::test::cli::show;
using namespace std::chrono_literals;

struct Interrupted {
  labmm::test::cli::Run run;
  double stop_s = 0.0;  // from the signal to the exit
};

// Starts `args`, waits for `ready` on its stderr, sends `signo`, waits for the exit.
Interrupted interrupt(Labmm& labmm, const std::vector<std::string>& args, const std::string& ready,
                      int signo, std::chrono::seconds ready_limit = 60s) {
  Interrupted r;
  const pid_t pid = labmm.spawn(args);
  EXPECT_GT(pid, 0);
  const bool seen = labmm::test::wait_for_text(labmm.err_path(), ready, ready_limit);
  EXPECT_TRUE(seen) << show(args) << ": no '" << ready << "' on stderr";
  const auto t0 = std::chrono::steady_clock::now();
  ::kill(pid, signo);
  r.run = labmm.finish(pid, 20s);
  r.stop_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_FALSE(r.run.timed_out) << show(args) << " did not stop";
  EXPECT_EQ(r.run.signal, signo) << show(args) << " exit " << r.run.exit_code << "\n" << r.run.err;
  EXPECT_LT(r.stop_s, 10.0) << show(args);
  return r;
}

}  // namespace

TEST(CliInterrupt, SimStopsAndPrintsItsPartialResult) {
  Labmm labmm;
  ASSERT_TRUE(labmm.ready());
  // The first mission event on stderr: the trial's loop is running.
  const auto r = interrupt(labmm, {"sim", "--json"}, "labmm sim: ", SIGINT);
  const auto doc = one_document(r.run.out);
  ASSERT_TRUE(doc.is_object()) << "'" << r.run.out << "'\n" << r.run.err;
  EXPECT_EQ(doc["outcome"], "interrupted");
  EXPECT_EQ(doc["interrupted"], true);
  EXPECT_TRUE(doc.contains("hash"));
  EXPECT_TRUE(doc.contains("perception"));
  EXPECT_GT(doc["sim_time_s"].get<double>(), 0.0);
}

TEST(CliInterrupt, SimWithoutJsonPrintsItsSummaryOnSigterm) {
  Labmm labmm;
  ASSERT_TRUE(labmm.ready());
  const auto r = interrupt(labmm, {"sim"}, "labmm sim: ", SIGTERM);
  EXPECT_NE(r.run.out.find("outcome        interrupted"), std::string::npos) << r.run.out;
}

TEST(CliInterrupt, ExecDemoStopsAndPrintsTheFramesRunSoFar) {
  Labmm labmm;
  ASSERT_TRUE(labmm.ready());
  // A live line comes every 0.5 s of simulated time (real time at --speed 1).
  const auto r =
      interrupt(labmm, {"exec-demo", "--duration", "600", "--speed", "1", "--json"}, "t=", SIGTERM);
  const auto doc = one_document(r.run.out);
  ASSERT_TRUE(doc.is_object()) << "'" << r.run.out << "'";
  EXPECT_EQ(doc["interrupted"], true);
  EXPECT_GT(doc["frames"].get<std::uint64_t>(), 0U);
  EXPECT_LT(doc["duration_s"].get<double>(), 600.0);
  EXPECT_FALSE(doc["tasks"].empty());
  EXPECT_LT(r.stop_s, 2.0);  // the paced sleep answers the flag within 50 ms
}

TEST(CliInterrupt, WorkspaceStopsAndPrintsThePartialVolume) {
  Labmm labmm;
  ASSERT_TRUE(labmm.ready());
  const auto png = (labmm.dir() / "map.png").string();
  const auto r = interrupt(labmm, {"workspace", "--samples", "100000000", "--png", png, "--json"},
                           "sampling", SIGINT);
  const auto doc = one_document(r.run.out);
  ASSERT_TRUE(doc.is_object()) << "'" << r.run.out << "'";
  EXPECT_EQ(doc["interrupted"], true);
  EXPECT_LT(doc["samples"].get<std::uint64_t>(), 100000000U);
  EXPECT_TRUE(doc["png"].is_null());  // no plot of a partial map
  EXPECT_FALSE(std::filesystem::exists(png));
}

TEST(CliInterrupt, GripperStopsWaitingAndReportsInterrupted) {
  Labmm labmm;
  ASSERT_TRUE(labmm.ready());
  // Closing on nothing at the slowest speed takes 2.5 s: the signal comes during the motion.
  const auto r = interrupt(
      labmm, {"gripper", "--simulated", "close", "--activate", "--speed", "0.02", "--json"},
      "labmm gripper: close at", SIGINT, 30s);
  const auto doc = one_document(r.run.out);
  ASSERT_TRUE(doc.is_object()) << "'" << r.run.out << "'";
  EXPECT_EQ(doc["ok"], false);
  EXPECT_EQ(doc["interrupted"], true);
  EXPECT_EQ(doc["error"]["kind"], "interrupted");
  EXPECT_TRUE(doc["status"].is_object());
  EXPECT_LT(r.stop_s, 2.0);
}
