// `labmm run` brings every device up before anything moves: the real `labmm run` child against
// an arm host that refuses, one that cannot be resolved, ports that accept but never answer, and
// (beside the real `labmm ur-emulator`) a gripper or camera on /dev/null. Each is exit 1 naming
// the device, with the simulated drives reporting that they received no wheel command and no
// drive was enabled; no case aborts (a thread left joinable while an exception unwound used to
// end the run in std::terminate). With every device up, the run starts, drives, and ends.
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "labmm/drivers/camera/recorded_sequence_source.hpp"
#include "labmm/test/child_process.hpp"

namespace {

namespace fs = std::filesystem;
using labmm::test::ProcessResult;
using nlohmann::json;

constexpr int kEmulatorOffset = 2750;  // beside the other loopback tests (ur 1700, run 2650)
constexpr int kNobodyOffset = 2850;    // nothing listens on 29999/30001/30004 + this
constexpr int kSilentOffset = 2950;    // the test listens there and never accepts nor writes

// A listening TCP socket on 127.0.0.1:port that never accepts: connects complete in the
// kernel's backlog, nothing is ever sent.
class SilentListener {
 public:
  explicit SilentListener(int port) {
    fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    const int one = 1;
    ::setsockopt(fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ok_ = ::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0 && ::listen(fd_, 8) == 0;
  }
  ~SilentListener() { ::close(fd_); }
  bool ok() const { return ok_; }

 private:
  int fd_ = -1;
  bool ok_ = false;
};

class RunBringUpTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    char tmpl[] = "/tmp/labmm_bring_up_XXXXXX";
    ASSERT_NE(::mkdtemp(tmpl), nullptr);
    dir_ = tmpl;
    fs::create_directories(dir_ / "seq");
    const cv::Mat frame(480, 640, CV_8UC3, cv::Scalar(90, 120, 140));
    using Seq = labmm::drivers::camera::RecordedSequenceSource;
    for (std::uint64_t i = 0; i < 3; ++i) {
      ASSERT_TRUE(cv::imwrite((dir_ / "seq" / Seq::colour_name(i)).string(), frame));
    }
    ASSERT_TRUE(cv::imwrite((dir_ / "cover.png").string(),
                            cv::Mat(48, 64, CV_8UC3, cv::Scalar(30, 90, 200))));
    emulator_ = labmm::test::spawn_process(
        {bin(), "ur-emulator", "--port-offset", std::to_string(kEmulatorOffset), "--running"},
        dir_ / "emu.out", dir_ / "emu.err");
    ASSERT_TRUE(labmm::test::wait_for_text(dir_ / "emu.out", "listening", std::chrono::seconds(20)))
        << labmm::test::read_text_file(dir_ / "emu.err");
  }
  static void TearDownTestSuite() {
    if (emulator_ > 0) {
      ::kill(emulator_, SIGTERM);
      labmm::test::wait_process(emulator_);
    }
    fs::remove_all(dir_);
  }

  static std::string bin() {
    const char* b = std::getenv("LABMM_BIN");
    return b != nullptr ? b : "";
  }

  // robot.yaml with the arm at host:offset, the given gripper and camera maps, simulated base.
  static std::string config(const std::string& host, int offset,
                            const std::string& gripper = "{backend: simulated}",
                            const std::string& camera =
                                "{backend: recorded, recorded_dir: seq, "
                                "intrinsics: {fx_px: 615, fy_px: 615, "
                                "cx_px: 320, cy_px: 240}}") {
    return "robot:\n  arm: {model: ur5e, host: " + host +
           ", port_offset: " + std::to_string(offset) + ", pc_host: 127.0.0.1}\n" +
           "  base: {backend: simulated}\n  camera: " + camera + "\n  gripper: " + gripper +
           "\n  objects:\n    - {name: book, template: cover.png, width_m: 0.17, height_m: 0.24}\n"
           "  hand_eye:\n    flange_T_camera: [1, 0, 0, 0.075, 0, 1, 0, 0, 0, 0, 1, 0.04, 0, 0, 0, "
           "1]\n  base_T_arm: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0.45, 0, 0, 0, 1]\n"
           "  task_table: {name: two_core, cpus: [0, 1]}\n"
           "  mission: {timeout_s: 30}\n  bring_up_timeout_s: 1.0\n";
  }

  static ProcessResult run(const std::string& name, const std::string& yaml,
                           const std::string& duration_s = "1") {
    const fs::path file = dir_ / (name + ".yaml");
    std::ofstream(file) << yaml;
    return labmm::test::run_process(
        {bin(), "run", "--config", file.string(), "--json", "--duration", duration_s},
        dir_ / (name + ".out"), dir_ / (name + ".err"));
  }

  // Exit 1 naming `key` and saying `says`, one JSON document, and the simulated drives told
  // nothing: no wheel speed, no enable, no frame at all.
  static void expect_device_failure(const ProcessResult& r, const std::string& key,
                                    const std::string& says) {
    std::fprintf(stderr, "%s", r.err.c_str());  // the run's own account, for the log
    ASSERT_EQ(r.exit_code, 1) << r.err;
    EXPECT_NE(r.err.find(key), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(says), std::string::npos) << r.err;
    const json j = json::parse(r.out);
    EXPECT_FALSE(j["ok"].get<bool>());
    EXPECT_EQ(j["error"]["kind"], "device");
    EXPECT_EQ(j["error"]["message"].get<std::string>().rfind(key, 0), 0u) << j.dump();
    ASSERT_TRUE(j.contains("simulated_base")) << j.dump();
    EXPECT_EQ(j["simulated_base"]["max_abs_setpoint_rpm"].get<double>(), 0.0);
    EXPECT_FALSE(j["simulated_base"]["any_enabled"].get<bool>());
    EXPECT_EQ(j["simulated_base"]["frames_in"].get<std::uint64_t>(), 0u);
    EXPECT_EQ(r.err.find("terminate"), std::string::npos) << r.err;
  }

  static inline fs::path dir_;
  static inline pid_t emulator_ = -1;
};

TEST_F(RunBringUpTest, AnArmThatDoesNotAnswerStopsTheRunBeforeAnythingMoves) {
  struct Case {
    const char* name;
    std::string host;
    int offset;
    const char* says;
  };
  const std::vector<Case> cases = {
      {"refused", "127.0.0.1", kNobodyOffset, "refused"},
      {"refused_other_loopback", "127.0.0.53", kNobodyOffset, "refused"},
      {"unresolvable", "no-such-host.invalid", kNobodyOffset, "cannot be resolved"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const auto t0 = std::chrono::steady_clock::now();
    expect_device_failure(run(c.name, config(c.host, c.offset)), "robot.arm.host", c.says);
    EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(10));
  }
}

TEST_F(RunBringUpTest, PortsThatAcceptButNeverAnswerTimeOut) {
  const SilentListener dashboard(29999 + kSilentOffset), primary(30001 + kSilentOffset),
      rtde(30004 + kSilentOffset);
  ASSERT_TRUE(dashboard.ok() && primary.ok() && rtde.ok());
  const auto t0 = std::chrono::steady_clock::now();
  expect_device_failure(run("silent", config("127.0.0.1", kSilentOffset)), "robot.arm.host",
                        "does not answer within 1.0 s");
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(10));
}

TEST_F(RunBringUpTest, AGripperOrCameraThatFailsIsExitOneNamingItNotAnAbort) {
  const std::string camera_null =
      "{backend: v4l2, colour_device: /dev/null, intrinsics: {fx_px: 615, fy_px: 615, cx_px: "
      "320, cy_px: 240}}";
  expect_device_failure(run("gripper_null", config("127.0.0.1", kEmulatorOffset,
                                                   "{backend: modbus, port: /dev/null}")),
                        "robot.gripper.port", "");
  expect_device_failure(
      run("camera_null", config("127.0.0.1", kEmulatorOffset, "{backend: simulated}", camera_null)),
      "robot.camera.colour_device", "/dev/null");
}

TEST_F(RunBringUpTest, WithEveryDeviceUpTheRunStartsAndTheBaseIsDriven) {
  const ProcessResult r = run("all_up", config("127.0.0.1", kEmulatorOffset), "2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("arm 127.0.0.1 answers"), std::string::npos) << r.err;
  const json j = json::parse(r.out);
  std::fprintf(stderr, "simulated_base: %s\n", j["simulated_base"].dump().c_str());
  EXPECT_TRUE(j["ok"].get<bool>()) << j.dump();
  ASSERT_TRUE(j.contains("simulated_base")) << j.dump();
  EXPECT_TRUE(j["simulated_base"]["started"].get<bool>());
  // The mission drives to the workstation first: the drives were enabled and told to turn.
  EXPECT_GT(j["simulated_base"]["frames_in"].get<std::uint64_t>(), 0u);
  EXPECT_TRUE(j["simulated_base"]["any_enabled"].get<bool>()) << j.dump();
}

}  // namespace
