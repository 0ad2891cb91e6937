// robot.yaml's depth keys (robot.camera.depth_device, depth_unit_m, max_skew_ms): defaults,
// ranges, and refusals that name the key. /dev/null stands in for the V4L2 nodes: the
// configuration only checks that they are character devices.
#include <gtest/gtest.h>

#include <stdlib.h>

#include <filesystem>
#include <regex>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "config/robot_config.hpp"

namespace {

namespace cfg = labmm::firmware::config;

std::string robot(const std::string& camera) {
  return "robot:\n"
         "  arm: {model: ur5e, host: 127.0.0.1, pc_host: localhost}\n"
         "  base: {backend: simulated}\n"
         "  camera:\n" +
         camera +
         "    intrinsics: {fx_px: 600, fy_px: 600, cx_px: 320, cy_px: 240}\n"
         "  gripper: {backend: simulated}\n"
         "  objects:\n"
         "    - {name: book, template: cover.png, width_m: 0.17, height_m: 0.24}\n"
         "  hand_eye:\n"
         "    flange_T_camera: [1, 0, 0, 0, 0, 1, 0, -0.07, 0, 0, 1, 0.035, 0, 0, 0, 1]\n"
         "  base_T_arm: [1, 0, 0, 0.28, 0, 1, 0, 0, 0, 0, 1, 0.42, 0, 0, 0, 1]\n";
}

constexpr const char* kV4l2 = "    backend: v4l2\n    colour_device: /dev/null\n    fps: 30\n";

class DepthConfig : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/labmm_depth_config_XXXXXX";
    ASSERT_NE(::mkdtemp(tmpl), nullptr);
    dir_ = tmpl;
    ASSERT_TRUE(cv::imwrite(dir_ + "/cover.png", cv::Mat(48, 64, CV_8UC3, cv::Scalar(1, 2, 3))));
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  cfg::RobotCameraConfig parse(const std::string& camera) const {
    return cfg::parse_robot_config(robot(camera), dir_).camera;
  }

  void expect_refused(const std::string& camera, const std::string& key,
                      const std::string& says) const {
    try {
      parse(camera);
      ADD_FAILURE() << "accepted; expected an error naming " << key;
    } catch (const cfg::ConfigError& e) {
      const std::string msg = e.what();
      EXPECT_EQ(msg.rfind(key + ":", 0), 0u) << msg;
      EXPECT_NE(msg.find(says), std::string::npos) << msg;
    }
  }

  std::string dir_;
};

TEST_F(DepthConfig, DefaultsAreOneMillimetreAndHalfAFrame) {
  const cfg::RobotCameraConfig c = parse(std::string(kV4l2) + "    depth_device: /dev/zero\n");
  EXPECT_EQ(c.depth_device, "/dev/zero");
  EXPECT_DOUBLE_EQ(c.depth_unit_m, 0.001);
  EXPECT_NEAR(c.max_skew_ms, 1000.0 / 30.0 / 2.0, 1e-9);
  const cfg::RobotCameraConfig d =
      parse(std::string(kV4l2) + "    depth_device: /dev/zero\n    depth_unit_m: 0.0001\n" +
            "    max_skew_ms: 5\n");
  EXPECT_DOUBLE_EQ(d.depth_unit_m, 0.0001);
  EXPECT_DOUBLE_EQ(d.max_skew_ms, 5.0);
  const cfg::RobotCameraConfig none = parse(kV4l2);
  EXPECT_TRUE(none.depth_device.empty());
  EXPECT_DOUBLE_EQ(none.max_skew_ms, 0.0);
}

constexpr const char* kRegistration =
    "    depth_registration:\n"
    "      width_px: 848\n"
    "      height_px: 480\n"
    "      intrinsics: {fx_px: 425, fy_px: 425, cx_px: 424, cy_px: 240}\n"
    "      colour_T_depth: [1, 0, 0, 0.015, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]\n";

TEST_F(DepthConfig, ARegistrationTakesTheDepthCamerasOwnCalibration) {
  const std::string v4l2 = std::string(kV4l2) + "    depth_device: /dev/zero\n";
  const cfg::RobotCameraConfig c = parse(v4l2 + kRegistration);
  ASSERT_TRUE(c.register_depth);
  EXPECT_EQ(c.depth_registration.width_px, 848);
  EXPECT_DOUBLE_EQ(c.depth_registration.fx_px, 425.0);
  EXPECT_DOUBLE_EQ(c.depth_registration.colour_T_depth.translation().x(), 0.015);
  EXPECT_FALSE(parse(v4l2).register_depth);
  // `labmm run --check` prints what was resolved.
  const nlohmann::json j = cfg::parse_robot_config(robot(v4l2 + kRegistration), dir_).to_json();
  EXPECT_EQ(j["camera"]["depth_registration"]["width_px"], 848);
  EXPECT_EQ(j["camera"]["depth_registration"]["colour_T_depth"][3], 0.015);
  EXPECT_NEAR(j["camera"]["max_skew_ms"].get<double>(), 1000.0 / 60.0, 1e-9);
  EXPECT_TRUE(cfg::parse_robot_config(robot(v4l2), dir_)
                  .to_json()["camera"]["depth_registration"]
                  .is_null());
  const std::string reg = kRegistration;
  expect_refused(std::string(kV4l2) + reg, "robot.camera.depth_registration", "needs");
  expect_refused(v4l2 + std::regex_replace(reg, std::regex("cx_px: 424"), "cx_px: 900"),
                 "robot.camera.depth_registration.intrinsics.cx_px", "outside");
  expect_refused(v4l2 + std::regex_replace(reg, std::regex("0.015"), "15"),
                 "robot.camera.depth_registration.colour_T_depth", "metres, not millimetres");
  expect_refused(v4l2 + std::regex_replace(reg, std::regex("      width_px: 848\n"), ""),
                 "robot.camera.depth_registration.width_px", "missing");
  expect_refused(v4l2 + std::regex_replace(reg, std::regex("1, 0, 0, 0.015"), "1, 0.2, 0, 0.015"),
                 "robot.camera.depth_registration.colour_T_depth", "orthonormal");
}

TEST_F(DepthConfig, DepthKeysAreCheckedWithTheKeyNamed) {
  const std::string v4l2 = kV4l2;
  expect_refused(v4l2 + "    depth_device: /dev/zero\n    max_skew_ms: 40\n",
                 "robot.camera.max_skew_ms", "outside");  // more than a frame at 30 fps
  expect_refused(v4l2 + "    depth_device: /dev/zero\n    max_skew_ms: 0\n",
                 "robot.camera.max_skew_ms", "outside");
  expect_refused(v4l2 + "    max_skew_ms: 5\n", "robot.camera.max_skew_ms", "needs");
  expect_refused(v4l2 + "    depth_device: /dev/zero\n    depth_unit_m: 0\n",
                 "robot.camera.depth_unit_m", "outside");
  expect_refused(v4l2 + "    depth_device: /dev/zero\n    depth_unit_m: metres\n",
                 "robot.camera.depth_unit_m", "must be a number");
  expect_refused(v4l2 + "    depth_device: /dev/null\n", "robot.camera.depth_device",
                 "is the colour device");
  expect_refused(v4l2 + "    depth_device: /dev/video-absent\n", "robot.camera.depth_device",
                 "does not exist");
  expect_refused(v4l2 + "    depth_device: /etc/hostname\n", "robot.camera.depth_device",
                 "not a device");
  expect_refused(v4l2 + "    depth_skew_ms: 5\n", "robot.camera.depth_skew_ms", "unknown key");
}

}  // namespace
