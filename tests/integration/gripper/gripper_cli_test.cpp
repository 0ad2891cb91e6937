// `labmm gripper` as a user runs it, on the simulated Hand-E behind a pty: one JSON document on
// stdout, and exit codes 0 (done), 1 (operation failed), 2 (bad input or configuration).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <nlohmann/json.hpp>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace {

struct CliRun {
  int exit_code = -1;
  std::string out;
};

CliRun labmm(const std::string& args) {
  const char* bin = std::getenv("LABMM_BIN");
  if (bin == nullptr) return {};
  const std::string cmd = std::string(bin) + " " + args + " 2>/dev/null";
  CliRun r;
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return r;
  std::array<char, 4096> buf{};
  for (std::size_t n; (n = std::fread(buf.data(), 1, buf.size(), p)) > 0;)
    r.out.append(buf.data(), n);
  const int status = pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

}  // namespace

TEST(GripperCli, ClosesOnASimulatedObject) {
  ASSERT_NE(std::getenv("LABMM_BIN"), nullptr);
  const CliRun r = labmm(
      "gripper --simulated --timeout-ms 250 --object-width-m 0.03 close --activate --force 100 "
      "--json");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["ok"].get<bool>());
  EXPECT_TRUE(j["error"].is_null());
  EXPECT_TRUE(j["status"]["holding"].get<bool>());
  EXPECT_EQ(j["status"]["object"], "holding");
  EXPECT_NEAR(j["status"]["opening_m"].get<double>(), 0.03, 0.05 / 255);
  EXPECT_TRUE(j["status"]["activated"].get<bool>());
}

TEST(GripperCli, ExitCodesSayWhatFailed) {
  ASSERT_NE(std::getenv("LABMM_BIN"), nullptr);
  // Not activated: the operation failed (1), and the JSON says why.
  CliRun r = labmm("gripper --simulated --timeout-ms 250 close --json");
  EXPECT_EQ(r.exit_code, 1);
  auto j = nlohmann::json::parse(r.out);
  EXPECT_FALSE(j["ok"].get<bool>());
  EXPECT_EQ(j["error"]["kind"], "not_activated");
  // Status of a fresh gripper is an answer, not a failure.
  r = labmm("gripper --simulated --timeout-ms 250 status --json");
  EXPECT_EQ(r.exit_code, 0);
  j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"]["state"], "inactive");
  // Bad input and configuration: 2.
  EXPECT_EQ(labmm("gripper --simulated close --force 300 --json").exit_code, 2);
  r = labmm("gripper --device /nonexistent/tty status --json");
  EXPECT_EQ(r.exit_code, 2);
  j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["error"]["kind"], "configuration");
}
