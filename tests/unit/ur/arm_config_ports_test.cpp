// robot.arm's ports: every port the configuration derives (the robot's 29999-30004 and the PC's
// 50001-50004, plus port_offset) must be a 16-bit port; an offset that would wrap is refused
// naming the key. The PC-side servers' interface and accepted peer are resolved here too.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "config/robot_config.hpp"
#include "labmm/drivers/camera/recorded_sequence_source.hpp"

namespace {

namespace fs = std::filesystem;
using labmm::firmware::config::ConfigError;
using labmm::firmware::config::parse_robot_config;

class ArmConfigPorts : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/labmm_arm_ports_XXXXXX";
    ASSERT_NE(::mkdtemp(tmpl), nullptr);
    dir_ = tmpl;
    fs::create_directories(dir_ / "seq");
    const cv::Mat img(48, 64, CV_8UC3, cv::Scalar(30, 90, 200));
    ASSERT_TRUE(cv::imwrite((dir_ / "cover.png").string(), img));
    ASSERT_TRUE(cv::imwrite(
        (dir_ / "seq" / labmm::drivers::camera::RecordedSequenceSource::colour_name(0)).string(),
        img));
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string config(const std::string& arm) const {
    return "robot:\n  arm: {model: ur5e, host: 127.0.0.1, pc_host: 127.0.0.1" + arm +
           "}\n"
           "  base: {backend: simulated}\n"
           "  camera:\n    backend: recorded\n    recorded_dir: seq\n    fps: 30\n"
           "    intrinsics: {fx_px: 600, fy_px: 600, cx_px: 320, cy_px: 240}\n"
           "  gripper: {backend: simulated, slave_id: 9}\n"
           "  objects:\n    - {name: book, template: cover.png, width_m: 0.17, height_m: 0.24}\n"
           "  hand_eye:\n"
           "    flange_T_camera: [1, 0, 0, 0, 0, 1, 0, -0.07, 0, 0, 1, 0.035, 0, 0, 0, 1]\n"
           "  base_T_arm: [0, -1, 0, 0.28, 1, 0, 0, 0, 0, 0, 1, 0.42, 0, 0, 0, 1]\n"
           "  task_table: {name: two_core, cpus: [0, 1]}\n";
  }
  std::string refusal(const std::string& arm) const {
    try {
      parse_robot_config(config(arm), dir_.string());
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "accepted";
  }
  fs::path dir_;
};

TEST_F(ArmConfigPorts, AnOffsetThatWouldWrapIsRefusedNamingTheKey) {
  // 50004 + 20000 would be 4468 in 16 bits, + 15535 would be port 3 (and 50001 + 15535 port 0).
  for (const char* offset : {"20000", "15535", "15532", "30000"}) {
    const std::string why = refusal(std::string(", port_offset: ") + offset);
    EXPECT_EQ(why.rfind("robot.arm.port_offset:", 0), 0U) << offset << ": " << why;
  }
}

TEST_F(ArmConfigPorts, TheLargestOffsetThatFitsIsAccepted) {
  const auto c = parse_robot_config(config(", port_offset: 15531"), dir_.string());
  EXPECT_EQ(c.arm.port_offset, 15531);
  EXPECT_EQ(50004 + c.arm.port_offset, 65535);
}

TEST_F(ArmConfigPorts, ThePcServersBindPcHostAndTakeOnlyTheController) {
  const auto c = parse_robot_config(config(""), dir_.string());
  EXPECT_EQ(c.arm.listen_host, "127.0.0.1");
  EXPECT_EQ(c.arm.accept_from, "127.0.0.1");
  const auto any =
      parse_robot_config(config(", listen_host: 0.0.0.0, accept_from: any"), dir_.string());
  EXPECT_EQ(any.arm.listen_host, "0.0.0.0");
  EXPECT_EQ(any.arm.accept_from, "");
  EXPECT_EQ(refusal(", accept_from: '300.1.2.3'").rfind("robot.arm.accept_from:", 0), 0U);
  EXPECT_EQ(refusal(", listen_host: 'a b'").rfind("robot.arm.listen_host:", 0), 0U);
}

}  // namespace
