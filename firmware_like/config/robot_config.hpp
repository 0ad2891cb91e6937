#pragma once
// robot.yaml: what `labmm run` needs to drive the real robot (docs/robot.yaml is the annotated
// example). Everything is checked when the file is read, before any device is opened: unknown
// and missing keys, addresses, ranges, rigid transforms, and that the files and devices named
// exist. Each error is a ConfigError whose message starts with the key path (`robot.arm.host:
// '300.1.2.3' is not an IPv4 address or host name`).
#include <array>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "config/config_error.hpp"

namespace labmm::firmware::config {

struct RobotArmConfig {
  std::string model = "ur5e";  // ur5e | ur5
  std::string host;            // the controller
  int port_offset = 0;         // added to the robot's ports and to the PC's 50001-50004
  std::string pc_host;         // this PC, as the controller reaches it (reverse connections)
  std::string listen_host;     // the interface the PC's servers bind (default: pc_host)
  std::string accept_from;     // the only client the PC's servers accept (default: host; "" any)
  bool headless = true;        // upload the program; false: the URCap fetches it (50002)
  int read_timeout_ms = 20;    // the program's keepalive
};

struct RobotBaseConfig {
  std::string backend = "socketcan";  // socketcan | simulated
  std::string can_interface = "can0";
};

struct RobotCameraConfig {
  std::string backend;          // v4l2 | recorded
  std::string colour_device;    // v4l2: /dev/videoN
  std::string depth_device;     // v4l2: the 16-bit depth stream (optional)
  double depth_unit_m = 0.001;  // metres per depth count (v4l2 depth and recorded depth PNGs)
  double max_skew_ms = 0.0;     // v4l2 + depth: colour-depth stamp bound (default: half a frame)
  std::string recorded_dir;     // recorded: colour_NNNNNN.png [+ depth_NNNNNN.png]
  bool loop = false;            // recorded: start again at the end
  double fps = 30.0;
  int width_px = 640;
  int height_px = 480;
  double fx_px = 615.0, fy_px = 615.0, cx_px = 320.0, cy_px = 240.0;
  // v4l2 + depth: the depth camera's own calibration, for a depth stream that is not registered
  // to the colour image (a D4xx over uvcvideo); the depth is then reprojected into colour.
  struct DepthRegistration {
    int width_px = 0;
    int height_px = 0;
    double fx_px = 0.0, fy_px = 0.0, cx_px = 0.0, cy_px = 0.0;
    Eigen::Isometry3d colour_T_depth = Eigen::Isometry3d::Identity();
  };
  bool register_depth = false;
  DepthRegistration depth_registration;
};

struct RobotGripperConfig {
  std::string backend = "modbus";  // modbus | simulated
  std::string port;                // modbus: the serial device
  int baud = 115200;
  int slave_id = 9;
  double simulated_object_width_m = 0.0;  // simulated: an object between the fingers (0: none)
};

// Where the workstation is and how the arm observes and follows (a subset of MissionOptions;
// absent keys keep the mission's defaults).
struct RobotMissionConfig {
  bool drive_base = true;
  double workstation_x_m = 0.30, workstation_y_m = 0.0, workstation_yaw_rad = 0.0;
  std::array<double, 3> observe_target_m = {0.65, 0.0, 0.33};
  // Where the base stands in the planning scene's frame (planners/collision's lab scene draws
  // the base at its origin; the workstation may be elsewhere).
  double scene_base_x_m = 0.0, scene_base_y_m = 0.0;
  double observe_stand_off_m = 0.45;
  double stand_off_m = 0.35;
  double timeout_s = 60.0;
};

struct RobotObjectConfig {
  std::string name;
  std::string template_path;  // resolved against the config file's folder
  double width_m = 0.0;
  double height_m = 0.0;
};

struct RobotTaskTableConfig {
  std::string name = "two_core";  // the mission's table (ARCHITECTURE.md's reference rates)
  std::vector<int> cpus{0, 1};    // CPU of table core 0, 1
  int fifo_priority = 80;
  bool lock_memory = true;
};

struct RobotConfig {
  RobotArmConfig arm;
  RobotBaseConfig base;
  RobotCameraConfig camera;
  RobotGripperConfig gripper;
  std::vector<RobotObjectConfig> objects;
  Eigen::Isometry3d flange_T_camera = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d base_T_arm = Eigen::Isometry3d::Identity();
  RobotTaskTableConfig task_table;
  RobotMissionConfig mission;
  // How long each device may take to answer when `run` starts (docs/robot.md, bring-up).
  double bring_up_timeout_s = 5.0;

  nlohmann::json to_json() const;  // the resolved configuration (`labmm run --check`)
};

// Parses a document; relative paths are resolved against `base_dir`. Throws ConfigError.
RobotConfig parse_robot_config(const std::string& yaml_text, const std::string& base_dir);
// Reads a file (a missing file names `--config`). Throws ConfigError.
RobotConfig load_robot_config(const std::string& path);

// True for a dotted-quad IPv4 address or an RFC 1123 host name.
bool is_host_address(const std::string& text);

}  // namespace labmm::firmware::config
