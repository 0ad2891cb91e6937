// robot.yaml: a good configuration resolves as written; each kind of bad configuration (unknown
// key, missing key, bad address, value out of range, non-rigid transform, missing file or
// device) is a ConfigError whose message starts with the offending key's path.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "config/robot_config.hpp"
#include "labmm/drivers/camera/recorded_sequence_source.hpp"

namespace {

namespace fs = std::filesystem;
using labmm::firmware::config::ConfigError;
using namespace labmm::firmware::config;

class RobotConfigTest : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/labmm_robot_config_XXXXXX";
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

  // A valid configuration on simulated base and gripper and a recorded camera (no devices).
  static std::string good() {
    return R"(robot:
  arm: {model: ur5e, host: 127.0.0.1, port_offset: 1800, pc_host: localhost}
  base: {backend: simulated}
  camera:
    backend: recorded
    recorded_dir: seq
    fps: 30
    intrinsics: {fx_px: 600, fy_px: 600, cx_px: 320, cy_px: 240}
  gripper: {backend: simulated, slave_id: 9}
  objects:
    - {name: book, template: cover.png, width_m: 0.17, height_m: 0.24}
  hand_eye:
    flange_T_camera: [1, 0, 0, 0, 0, 1, 0, -0.07, 0, 0, 1, 0.035, 0, 0, 0, 1]
  base_T_arm: [0, -1, 0, 0.28, 1, 0, 0, 0, 0, 0, 1, 0.42, 0, 0, 0, 1]
  task_table: {name: two_core, cpus: [0, 1]}
)";
  }

  RobotConfig parse(const std::string& text) const {
    return parse_robot_config(text, dir_.string());
  }

  // Replaces the first match of `from` (a regex) in the good configuration.
  static std::string with(const std::string& from, const std::string& to) {
    const std::string g = good();
    const std::string out =
        std::regex_replace(g, std::regex(from), to, std::regex_constants::format_first_only);
    EXPECT_NE(out, g) << "pattern not found: " << from;
    return out;
  }

  // The error of parsing `text`, which must start with `key` followed by ':'.
  void expect_refused(const std::string& text, const std::string& key,
                      const std::string& says = "") const {
    try {
      parse(text);
      ADD_FAILURE() << "accepted; expected an error naming " << key;
    } catch (const ConfigError& e) {
      const std::string msg = e.what();
      EXPECT_EQ(msg.rfind(key + ":", 0), 0u) << msg;
      EXPECT_NE(msg.find(says), std::string::npos) << msg;
    }
  }

  fs::path dir_;
};

TEST_F(RobotConfigTest, AGoodConfigurationResolvesAsWritten) {
  const RobotConfig c = parse(good());
  EXPECT_EQ(c.arm.host, "127.0.0.1");
  EXPECT_EQ(c.arm.port_offset, 1800);
  EXPECT_EQ(c.arm.pc_host, "localhost");
  EXPECT_EQ(c.base.backend, "simulated");
  EXPECT_EQ(c.camera.recorded_dir, (dir_ / "seq").string());
  EXPECT_EQ(c.gripper.backend, "simulated");
  ASSERT_EQ(c.objects.size(), 1u);
  EXPECT_EQ(c.objects[0].template_path, (dir_ / "cover.png").string());
  EXPECT_DOUBLE_EQ(c.objects[0].height_m, 0.24);
  EXPECT_DOUBLE_EQ(c.flange_T_camera.translation().y(), -0.07);
  EXPECT_DOUBLE_EQ(c.base_T_arm.linear()(0, 1), -1.0);  // row-major
  EXPECT_EQ(c.to_json()["base_T_arm"][1], -1.0);
}

TEST_F(RobotConfigTest, UnknownKeysAreRefusedWithTheirPath) {
  expect_refused(with("host: 127", "hots: 127"), "robot.arm.hots", "unknown key");
  expect_refused(with("backend: simulated\\}", "backend: simulated, speed: 3}"), "robot.base.speed",
                 "unknown key");
  expect_refused(with("fx_px: 600", "fx: 600"), "robot.camera.intrinsics.fx", "unknown key");
  expect_refused(with("name: book", "name: book, mass_kg: 1"), "robot.objects[0].mass_kg",
                 "unknown key");
  expect_refused(good() + "extra: 1\n", "extra", "unknown key");
  expect_refused(with("  task_table", "  taskt_able"), "robot.taskt_able", "unknown key");
}

TEST_F(RobotConfigTest, MissingKeysAreNamed) {
  expect_refused(with("host: 127.0.0.1, ", ""), "robot.arm.host", "missing");
  expect_refused(with(", pc_host: localhost", ""), "robot.arm.pc_host", "missing");
  expect_refused(with("  gripper: .*\\n", ""), "robot.gripper", "missing");
  expect_refused(with("    intrinsics: .*\\n", ""), "robot.camera.intrinsics", "missing");
  expect_refused(with(", height_m: 0.24", ""), "robot.objects[0].height_m", "missing");
  expect_refused(with("backend: simulated\\}", "backend: socketcan}"), "robot.base.can_interface",
                 "missing");
  expect_refused(with("backend: simulated, slave_id: 9", "backend: modbus"), "robot.gripper.port",
                 "missing");
  expect_refused("robot:\n  arm: {}\n", "robot.arm.host", "missing");
  expect_refused("", "robot", "missing");
}

TEST_F(RobotConfigTest, BadAddressesAreNamed) {
  for (const char* bad : {"300.1.2.3", "1.2.3", "10.0.0.", "-robot", "ur5e_arm", "a..b"}) {
    expect_refused(with("host: 127.0.0.1", std::string("host: \"") + bad + "\""), "robot.arm.host",
                   "not an IPv4 address");
  }
  expect_refused(with("pc_host: localhost", "pc_host: \"pc host\""), "robot.arm.pc_host");
  EXPECT_TRUE(is_host_address("ur5e-01.lab.example"));
  EXPECT_TRUE(is_host_address("192.168.56.101"));
  expect_refused(with("backend: simulated\\}", "backend: socketcan, can_interface: can0/1}"),
                 "robot.base.can_interface");
}

TEST_F(RobotConfigTest, OutOfRangeValuesAreNamedWithTheRange) {
  expect_refused(with("port_offset: 1800", "port_offset: 40000"), "robot.arm.port_offset",
                 "40000 is outside [0, 15531]");
  expect_refused(with("fps: 30", "fps: 0"), "robot.camera.fps", "outside");
  expect_refused(with("slave_id: 9", "slave_id: 248"), "robot.gripper.slave_id", "outside");
  expect_refused(with("slave_id: 9", "slave_id: 9, baud: 12345"), "robot.gripper.baud");
  expect_refused(with("width_m: 0.17", "width_m: 2.5"), "robot.objects[0].width_m",
                 "2.5 is outside [0.02, 1]");
  expect_refused(with("cx_px: 320", "cx_px: 900"), "robot.camera.intrinsics.cx_px", "outside");
  expect_refused(with("model: ur5e", "model: ur10"), "robot.arm.model", "not one of");
  expect_refused(with("port_offset: 1800", "port_offset: lots"), "robot.arm.port_offset",
                 "integer");
  expect_refused(with("cpus: \\[0, 1\\]", "cpus: [0]"), "robot.task_table.cpus");
  expect_refused(good() + "  mission: {stand_off_m: 2.0}\n", "robot.mission.stand_off_m",
                 "outside [0.15, 0.8]");
  expect_refused(good() + "  mission: {observe_target_m: [0.6, 0.0]}\n",
                 "robot.mission.observe_target_m", "3 numbers");
  expect_refused(with("slave_id: 9", "slave_id: 9, simulated_object_width_m: 0.2"),
                 "robot.gripper.simulated_object_width_m", "outside");
}

TEST_F(RobotConfigTest, TheMissionSectionOverridesOnlyWhatItNames) {
  const RobotConfig c = parse(good() + "  mission: {drive_base: false, stand_off_m: 0.45}\n");
  EXPECT_FALSE(c.mission.drive_base);
  EXPECT_DOUBLE_EQ(c.mission.stand_off_m, 0.45);
  EXPECT_DOUBLE_EQ(c.mission.observe_stand_off_m, RobotMissionConfig{}.observe_stand_off_m);
}

TEST_F(RobotConfigTest, TransformsMustBeRigid) {
  expect_refused(with("\\[1, 0, 0, 0, 0, 1, 0, -0.07", "[2, 0, 0, 0, 0, 1, 0, -0.07"),
                 "robot.hand_eye.flange_T_camera", "orthonormal");
  expect_refused(with("0, 0, 0, 1\\]\n  base_T_arm", "0, 0, 1, 1]\n  base_T_arm"),
                 "robot.hand_eye.flange_T_camera", "last row");
  expect_refused(with("base_T_arm: \\[0, -1, 0, 0.28,", "base_T_arm: [0, -1, 0,"),
                 "robot.base_T_arm", "16 numbers");
  // A reflection is orthonormal but not a rotation.
  expect_refused(with("base_T_arm: \\[0, -1, 0, 0.28, 1, 0", "base_T_arm: [0, 1, 0, 0.28, 1, 0"),
                 "robot.base_T_arm", "right-handed");
}

// The probe's cases (issue 18, items 8 and 9): a file yaml-cpp reads, or values each in range,
// that a robot must still refuse, each naming the key.
TEST_F(RobotConfigTest, ConfigurationsThatLookFineButAreNotAreRefusedNamingTheKey) {
  struct Case {
    std::string text;
    std::string key;
    std::string says;
  };
  const std::vector<Case> cases = {
      // yaml-cpp keeps the first of two equal keys: a robot file must not be half-read.
      {with("host: 127.0.0.1", "host: 127.0.0.1, host: 10.0.0.9"), "robot.arm.host",
       "duplicate key"},
      {good() + "  task_table: {cpus: [0, 1]}\n", "robot.task_table", "duplicate key"},
      {good() + "---\nrobot: {}\n", "robot", "2 YAML documents"},
      {good() + "  ? [a, b]\n  : 1\n", "robot", "a key must be a plain string"},
      {with("name: book", "name: b\xE9k"), "robot.objects[0].name", "not valid UTF-8"},
      // Rigid transforms in metres, but not where a camera or an arm can be.
      {with("0, 1, 0, -0.07", "0, 1, 0, -5.07"), "robot.hand_eye.flange_T_camera",
       "m from the flange (at most 0.3 m"},
      {with("0, -1, 0, 0.28", "0, -1, 0, 999"), "robot.base_T_arm",
       "m from the base's origin (at most 2 m"},
      // Two executives on one CPU, and a CPU this process cannot be pinned to.
      {with("cpus: \\[0, 1\\]", "cpus: [1, 1]"), "robot.task_table.cpus", "both table cores"},
      {with("cpus: \\[0, 1\\]", "cpus: [0, 1023]"), "robot.task_table.cpus[1]",
       "CPU 1023 is not one this process may run on"},
      {good() + "  bring_up_timeout_s: 0\n", "robot.bring_up_timeout_s", "outside [0.1, 60]"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.key + " / " + c.says);
    expect_refused(c.text, c.key, c.says);
  }
}

TEST_F(RobotConfigTest, OnlyARegularFileIsAConfiguration) {
  try {
    load_robot_config(dir_.string());
    ADD_FAILURE() << "accepted a directory";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("--config: '" + dir_.string() + "' is not a regular", 0),
              0u)
        << e.what();
  }
}

TEST_F(RobotConfigTest, FilesAndDevicesMustExist) {
  expect_refused(with("template: cover.png", "template: nothing.png"), "robot.objects[0].template",
                 "cannot read");
  expect_refused(with("recorded_dir: seq", "recorded_dir: nowhere"), "robot.camera.recorded_dir",
                 "not a directory");
  expect_refused(with("backend: simulated, slave_id: 9", "backend: modbus, port: /dev/ttyNOPE9"),
                 "robot.gripper.port", "does not exist");
  expect_refused(with("backend: recorded\n    recorded_dir: seq",
                      "backend: v4l2\n    colour_device: /etc/hostname"),
                 "robot.camera.colour_device", "not a device");
  try {
    load_robot_config((dir_ / "absent.yaml").string());
    ADD_FAILURE() << "accepted a missing file";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("--config:", 0), 0u) << e.what();
  }
}

TEST_F(RobotConfigTest, TheDocumentedExampleIsValidUpToItsDevices) {
  // docs/robot.yaml names the robot's devices, which this machine lacks: it must get as far as
  // the first device check (so its keys, ranges and transforms are all valid).
  try {
    load_robot_config(std::string(LABMM_DOCS_DIR) + "/robot.yaml");
    SUCCEED();
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_TRUE(msg.find("does not exist") != std::string::npos ||
                msg.find("cannot read") != std::string::npos)
        << msg;
  }
}

}  // namespace
