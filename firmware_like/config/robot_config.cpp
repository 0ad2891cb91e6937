#include "config/robot_config.hpp"

#include <arpa/inet.h>
#include <sched.h>
#include <sys/stat.h>
#include <yaml-cpp/yaml.h>

#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <numbers>
#include <optional>
#include <sstream>

#include <opencv2/imgcodecs.hpp>

#include "config/yaml_document.hpp"
#include "labmm/drivers/camera/recorded_sequence_source.hpp"

namespace labmm::firmware::config {

namespace fs = std::filesystem;

namespace {

std::string show(double v) {
  std::ostringstream ss;
  ss << v;
  return ss.str();
}

// One YAML map at a key path: unknown keys are refused at once (a typo of a required key says
// "unknown key", not "missing"), and every accessor names the full path in its error.
class Section {
 public:
  Section(const YAML::Node& node, std::string path, std::initializer_list<const char*> allowed)
      : node_(node), path_(std::move(path)) {
    if (!node_ || !node_.IsMap()) throw ConfigError(path_ + ": must be a map");
    for (const auto& kv : node_) {
      const std::string key = kv.first.as<std::string>();
      bool known = false;
      for (const char* a : allowed) known = known || key == a;
      if (!known) throw ConfigError(at(key) + ": unknown key");
    }
  }

  std::string at(const std::string& key) const { return path_ + "." + key; }
  bool has(const char* key) const { return static_cast<bool>(node_[key]); }
  YAML::Node node(const char* key) const { return node_[key]; }

  YAML::Node required(const char* key) const {
    if (!node_[key]) throw ConfigError(at(key) + ": missing");
    return node_[key];
  }

  std::string text(const char* key, std::optional<std::string> fallback = std::nullopt) const {
    if (!node_[key]) {
      if (fallback) return *fallback;
      throw ConfigError(at(key) + ": missing");
    }
    const YAML::Node n = node_[key];
    if (!n.IsScalar()) throw ConfigError(at(key) + ": must be a string");
    return n.as<std::string>();
  }

  std::string one_of(const char* key, std::initializer_list<const char*> values,
                     std::optional<std::string> fallback = std::nullopt) const {
    const std::string v = text(key, fallback);
    std::string list;
    for (const char* a : values) {
      if (v == a) return v;
      list += list.empty() ? a : std::string(", ") + a;
    }
    throw ConfigError(at(key) + ": '" + v + "' is not one of " + list);
  }

  double number(const char* key, double lo, double hi, std::optional<double> fallback) const {
    if (!node_[key]) {
      if (fallback) return *fallback;
      throw ConfigError(at(key) + ": missing");
    }
    return number_of(node_[key], at(key), lo, hi);
  }

  int integer(const char* key, int lo, int hi, std::optional<int> fallback) const {
    if (!node_[key]) {
      if (fallback) return *fallback;
      throw ConfigError(at(key) + ": missing");
    }
    return integer_of(node_[key], at(key), lo, hi);
  }

  bool boolean(const char* key, bool fallback) const {
    if (!node_[key]) return fallback;
    try {
      return node_[key].as<bool>();
    } catch (const YAML::Exception&) {
      throw ConfigError(at(key) + ": must be true or false");
    }
  }

  static double number_of(const YAML::Node& n, const std::string& where, double lo, double hi) {
    double v = 0.0;
    try {
      if (!n.IsScalar()) throw YAML::Exception(YAML::Mark(), "");
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      throw ConfigError(where + ": must be a number");
    }
    if (!std::isfinite(v)) throw ConfigError(where + ": must be finite");
    if (v < lo || v > hi) {
      throw ConfigError(where + ": " + show(v) + " is outside [" + show(lo) + ", " + show(hi) +
                        "]");
    }
    return v;
  }

  static int integer_of(const YAML::Node& n, const std::string& where, int lo, int hi) {
    long long v = 0;
    try {
      if (!n.IsScalar()) throw YAML::Exception(YAML::Mark(), "");
      v = n.as<long long>();
    } catch (const YAML::Exception&) {
      throw ConfigError(where + ": must be an integer");
    }
    if (v < lo || v > hi) {
      throw ConfigError(where + ": " + std::to_string(v) + " is outside [" + std::to_string(lo) +
                        ", " + std::to_string(hi) + "]");
    }
    return static_cast<int>(v);
  }

 private:
  YAML::Node node_;
  std::string path_;
};

// 16 numbers, row-major, a rigid transform (orthonormal rotation, last row 0 0 0 1), metres.
Eigen::Isometry3d pose_of(const YAML::Node& n, const std::string& where) {
  if (!n || !n.IsSequence() || n.size() != 16) {
    throw ConfigError(where + ": must be 16 numbers (a 4x4 matrix, row-major, metres)");
  }
  Eigen::Matrix4d m;
  for (int k = 0; k < 16; ++k) {
    m(k / 4, k % 4) = Section::number_of(n[static_cast<std::size_t>(k)],
                                         where + "[" + std::to_string(k) + "]", -1e3, 1e3);
  }
  if ((m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).norm() > 1e-9) {
    throw ConfigError(where + ": the last row must be 0 0 0 1");
  }
  const Eigen::Matrix3d r = m.topLeftCorner<3, 3>();
  const double ortho = (r.transpose() * r - Eigen::Matrix3d::Identity()).norm();
  if (ortho > 1e-6 || r.determinant() < 0.0) {
    throw ConfigError(where + ": the rotation is not orthonormal and right-handed (|RᵀR - I| = " +
                      show(ortho) + ")");
  }
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.matrix() = m;
  return t;
}

constexpr double kMaxHandEyeOffsetM = 0.3;
constexpr double kMaxBaseToArmM = 2.0;

void require_within(const Eigen::Isometry3d& t, const std::string& where, double max_m,
                    const char* what, const char* from) {
  const double d = t.translation().norm();
  if (d > max_m) {
    throw ConfigError(where + ": " + what + " " + show(d) + " m " + from + " (at most " +
                      show(max_m) + " m; metres, not millimetres)");
  }
}

std::string host_of(const Section& s, const char* key) {
  const std::string v = s.text(key);
  if (!is_host_address(v)) {
    throw ConfigError(s.at(key) + ": '" + v + "' is not an IPv4 address or host name");
  }
  return v;
}

std::string resolve(const std::string& base_dir, const std::string& p) {
  const fs::path path(p);
  return path.is_absolute() || base_dir.empty() ? p : (fs::path(base_dir) / path).string();
}

void require_char_device(const Section& s, const char* key, const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    throw ConfigError(s.at(key) + ": '" + path + "' does not exist");
  }
  if (!S_ISCHR(st.st_mode)) {
    throw ConfigError(s.at(key) + ": '" + path + "' is not a device");
  }
}

RobotArmConfig parse_arm(const YAML::Node& n) {
  const Section s(n, "robot.arm",
                  {"model", "host", "port_offset", "pc_host", "headless", "read_timeout_ms",
                   "listen_host", "accept_from"});
  RobotArmConfig a;
  a.model = s.one_of("model", {"ur5e", "ur5"}, std::string("ur5e"));
  a.host = host_of(s, "host");
  // The highest port, the PC's 50004 + offset, must still be a 16-bit port.
  a.port_offset = s.integer("port_offset", 0, 65535 - 50004, 0);
  a.pc_host = host_of(s, "pc_host");
  a.listen_host = s.has("listen_host") ? host_of(s, "listen_host") : a.pc_host;
  const std::string from = s.text("accept_from", a.host);
  if (from != "any" && !is_host_address(from)) {
    throw ConfigError(s.at("accept_from") + ": '" + from +
                      "' is not an IPv4 address, a host name or 'any'");
  }
  a.accept_from = from == "any" ? std::string() : from;
  a.headless = s.boolean("headless", true);
  a.read_timeout_ms = s.integer("read_timeout_ms", 2, 200, 20);
  return a;
}

RobotBaseConfig parse_base(const YAML::Node& n) {
  const Section s(n, "robot.base", {"backend", "can_interface"});
  RobotBaseConfig b;
  b.backend = s.one_of("backend", {"socketcan", "simulated"}, std::string("socketcan"));
  if (b.backend == "socketcan") {
    b.can_interface = s.text("can_interface");
    bool ok = !b.can_interface.empty() && b.can_interface.size() <= 15;  // IFNAMSIZ - 1
    for (char c : b.can_interface) {
      ok = ok && (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.');
    }
    if (!ok) {
      throw ConfigError(s.at("can_interface") + ": '" + b.can_interface +
                        "' is not an interface name (1-15 of A-Z a-z 0-9 _ - .)");
    }
  }
  return b;
}

// `{fx_px, fy_px, cx_px, cy_px}` of a width x height image (the principal point inside it),
// into fx, fy, cx, cy.
void parse_intrinsics(const YAML::Node& n, const std::string& path, int width_px, int height_px,
                      std::array<double*, 4> out) {
  const Section k(n, path, {"fx_px", "fy_px", "cx_px", "cy_px"});
  *out[0] = k.number("fx_px", 1.0, 1e5, std::nullopt);
  *out[1] = k.number("fy_px", 1.0, 1e5, std::nullopt);
  *out[2] = k.number("cx_px", 0.0, width_px, std::nullopt);
  *out[3] = k.number("cy_px", 0.0, height_px, std::nullopt);
}

RobotCameraConfig parse_camera(const YAML::Node& n, const std::string& base_dir) {
  const Section s(
      n, "robot.camera",
      {"backend", "colour_device", "depth_device", "depth_unit_m", "max_skew_ms",
       "depth_registration", "recorded_dir", "loop", "fps", "width_px", "height_px", "intrinsics"});
  RobotCameraConfig c;
  c.backend = s.one_of("backend", {"v4l2", "recorded"});
  c.fps = s.number("fps", 1.0, 240.0, 30.0);
  c.width_px = s.integer("width_px", 16, 8192, 640);
  c.height_px = s.integer("height_px", 16, 8192, 480);
  // A D4xx's Z16 counts 1 mm by default (its depth units setting can make that 0.1 mm).
  c.depth_unit_m = s.number("depth_unit_m", 1e-6, 0.1, 0.001);
  // Values first, devices after, so a file for another machine is checked as far as it can be.
  const bool with_depth = c.backend == "v4l2" && s.has("depth_device");
  if (s.has("max_skew_ms") && !with_depth) {
    throw ConfigError(s.at("max_skew_ms") + ": needs robot.camera.depth_device (backend v4l2)");
  }
  // Streams at the same rate are never more than half a frame apart: the default pairs every
  // frame of two free-running streams, and a bound above a whole frame would pair stale depth.
  const double frame_ms = 1000.0 / c.fps;
  c.max_skew_ms = with_depth ? s.number("max_skew_ms", 0.1, frame_ms, frame_ms / 2.0) : 0.0;
  if (s.has("depth_registration")) {
    if (!with_depth) {
      throw ConfigError(s.at("depth_registration") +
                        ": needs robot.camera.depth_device (backend v4l2)");
    }
    const Section r(s.node("depth_registration"), "robot.camera.depth_registration",
                    {"width_px", "height_px", "intrinsics", "colour_T_depth"});
    RobotCameraConfig::DepthRegistration& d = c.depth_registration;
    d.width_px = r.integer("width_px", 16, 8192, std::nullopt);
    d.height_px = r.integer("height_px", 16, 8192, std::nullopt);
    parse_intrinsics(r.required("intrinsics"), r.at("intrinsics"), d.width_px, d.height_px,
                     {&d.fx_px, &d.fy_px, &d.cx_px, &d.cy_px});
    d.colour_T_depth = pose_of(r.required("colour_T_depth"), r.at("colour_T_depth"));
    // The two imagers of one camera are centimetres apart, not metres: a bigger offset is a
    // transform in the wrong unit or the wrong direction.
    if (d.colour_T_depth.translation().norm() > 0.5) {
      throw ConfigError(r.at("colour_T_depth") + ": the cameras are " +
                        show(d.colour_T_depth.translation().norm()) +
                        " m apart (at most 0.5 m; metres, not millimetres)");
    }
    c.register_depth = true;
  }
  if (c.backend == "v4l2") {
    c.colour_device = s.text("colour_device");
    if (with_depth) {
      c.depth_device = s.text("depth_device");
      if (c.depth_device == c.colour_device) {
        throw ConfigError(s.at("depth_device") + ": '" + c.depth_device +
                          "' is the colour device; the depth stream is another V4L2 node");
      }
    }
    require_char_device(s, "colour_device", c.colour_device);
    if (with_depth) require_char_device(s, "depth_device", c.depth_device);
  } else {
    c.recorded_dir = resolve(base_dir, s.text("recorded_dir"));
    c.loop = s.boolean("loop", false);
    const std::string first =
        (fs::path(c.recorded_dir) / drivers::camera::RecordedSequenceSource::colour_name(0))
            .string();
    if (!fs::is_directory(c.recorded_dir)) {
      throw ConfigError(s.at("recorded_dir") + ": '" + c.recorded_dir + "' is not a directory");
    }
    if (!fs::is_regular_file(first)) {
      throw ConfigError(s.at("recorded_dir") + ": '" + c.recorded_dir + "' has no " +
                        drivers::camera::RecordedSequenceSource::colour_name(0));
    }
  }
  parse_intrinsics(s.required("intrinsics"), s.at("intrinsics"), c.width_px, c.height_px,
                   {&c.fx_px, &c.fy_px, &c.cx_px, &c.cy_px});
  return c;
}

RobotGripperConfig parse_gripper(const YAML::Node& n) {
  const Section s(n, "robot.gripper",
                  {"backend", "port", "baud", "slave_id", "simulated_object_width_m"});
  RobotGripperConfig g;
  g.backend = s.one_of("backend", {"modbus", "simulated"}, std::string("modbus"));
  g.baud = s.integer("baud", 1200, 115200, 115200);
  if (g.baud != 9600 && g.baud != 19200 && g.baud != 38400 && g.baud != 57600 && g.baud != 115200) {
    throw ConfigError(s.at("baud") + ": " + std::to_string(g.baud) +
                      " is not one of 9600, 19200, 38400, 57600, 115200");
  }
  g.slave_id = s.integer("slave_id", 1, 247, 9);  // Modbus unicast addresses
  if (g.backend == "simulated") {
    g.simulated_object_width_m = s.number("simulated_object_width_m", 0.0, 0.05, 0.0);
  } else if (s.has("simulated_object_width_m")) {
    throw ConfigError(s.at("simulated_object_width_m") + ": only with backend: simulated");
  }
  if (g.backend == "modbus") {
    g.port = s.text("port");
    require_char_device(s, "port", g.port);
  }
  return g;
}

std::vector<RobotObjectConfig> parse_objects(const YAML::Node& n, const std::string& base_dir) {
  if (!n || !n.IsSequence() || n.size() == 0) {
    throw ConfigError("robot.objects: must be a list of at least one object");
  }
  std::vector<RobotObjectConfig> out;
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string path = "robot.objects[" + std::to_string(i) + "]";
    const Section s(n[i], path, {"name", "template", "width_m", "height_m"});
    RobotObjectConfig o;
    o.name = s.text("name");
    o.template_path = resolve(base_dir, s.text("template"));
    // A planar object the Hand-E (50 mm stroke) grasps by an edge and the camera sees whole.
    o.width_m = s.number("width_m", 0.02, 1.0, std::nullopt);
    o.height_m = s.number("height_m", 0.02, 1.0, std::nullopt);
    if (cv::imread(o.template_path, cv::IMREAD_GRAYSCALE).empty()) {
      throw ConfigError(s.at("template") + ": cannot read an image from '" + o.template_path + "'");
    }
    out.push_back(o);
  }
  return out;
}

RobotTaskTableConfig parse_task_table(const YAML::Node& n) {
  RobotTaskTableConfig t;
  if (!n) return t;
  const Section s(n, "robot.task_table", {"name", "cpus", "fifo_priority", "lock_memory"});
  t.name = s.one_of("name", {"two_core"}, std::string("two_core"));
  if (s.has("cpus")) {
    const YAML::Node c = s.node("cpus");
    if (!c.IsSequence() || c.size() != 2) {
      throw ConfigError(s.at("cpus") + ": must be a list of 2 CPU numbers (table cores 0, 1)");
    }
    t.cpus.clear();
    for (std::size_t i = 0; i < 2; ++i) {
      t.cpus.push_back(
          Section::integer_of(c[i], s.at("cpus") + "[" + std::to_string(i) + "]", 0, 1023));
    }
    if (t.cpus[0] == t.cpus[1]) {
      throw ConfigError(s.at("cpus") + ": both table cores on CPU " + std::to_string(t.cpus[0]) +
                        " (each core's executive needs a CPU of its own)");
    }
  }
  t.fifo_priority = s.integer("fifo_priority", 1, 98, 80);  // 99 is the watchdogs'
  t.lock_memory = s.boolean("lock_memory", true);
  return t;
}

// The executives are pinned to the table's CPUs: one this process may not run on (absent,
// offline, or outside its cpuset) cannot be pinned, so the file does not fit this machine.
void require_cpus_here(const RobotTaskTableConfig& t) {
  cpu_set_t allowed;
  CPU_ZERO(&allowed);
  if (::sched_getaffinity(0, sizeof allowed, &allowed) != 0) return;
  std::string here;
  for (int cpu = 0; cpu < CPU_SETSIZE; ++cpu) {
    if (CPU_ISSET(cpu, &allowed)) here += (here.empty() ? "" : ", ") + std::to_string(cpu);
  }
  for (std::size_t i = 0; i < t.cpus.size(); ++i) {
    if (!CPU_ISSET(t.cpus[i], &allowed)) {
      throw ConfigError("robot.task_table.cpus[" + std::to_string(i) + "]: CPU " +
                        std::to_string(t.cpus[i]) +
                        " is not one this process may run on (CPUs here: " + here + ")");
    }
  }
}

RobotMissionConfig parse_mission(const YAML::Node& n) {
  RobotMissionConfig m;
  if (!n) return m;
  const Section s(n, "robot.mission",
                  {"drive_base", "workstation_x_m", "workstation_y_m", "workstation_yaw_rad",
                   "observe_target_m", "observe_stand_off_m", "stand_off_m", "timeout_s",
                   "scene_base_x_m", "scene_base_y_m"});
  m.scene_base_x_m = s.number("scene_base_x_m", -5.0, 5.0, m.scene_base_x_m);
  m.scene_base_y_m = s.number("scene_base_y_m", -5.0, 5.0, m.scene_base_y_m);
  m.drive_base = s.boolean("drive_base", m.drive_base);
  m.workstation_x_m = s.number("workstation_x_m", -20.0, 20.0, m.workstation_x_m);
  m.workstation_y_m = s.number("workstation_y_m", -20.0, 20.0, m.workstation_y_m);
  m.workstation_yaw_rad =
      s.number("workstation_yaw_rad", -std::numbers::pi, std::numbers::pi, m.workstation_yaw_rad);
  if (s.has("observe_target_m")) {
    const YAML::Node t = s.node("observe_target_m");
    if (!t.IsSequence() || t.size() != 3) {
      throw ConfigError(s.at("observe_target_m") + ": must be 3 numbers (DH base frame, m)");
    }
    for (std::size_t i = 0; i < 3; ++i) {
      m.observe_target_m[i] = Section::number_of(
          t[i], s.at("observe_target_m") + "[" + std::to_string(i) + "]", -1.5, 1.5);
    }
  }
  // The UR5e reaches 0.85 m; the camera needs some distance to focus and to see the object.
  m.observe_stand_off_m = s.number("observe_stand_off_m", 0.15, 0.8, m.observe_stand_off_m);
  m.stand_off_m = s.number("stand_off_m", 0.15, 0.8, m.stand_off_m);
  m.timeout_s = s.number("timeout_s", 1.0, 3600.0, m.timeout_s);
  return m;
}

}  // namespace

bool is_host_address(const std::string& v) {
  if (v.empty() || v.size() > 253) return false;
  bool numeric = true;
  for (char c : v) numeric = numeric && (std::isdigit(static_cast<unsigned char>(c)) || c == '.');
  if (numeric) {
    in_addr addr{};
    return ::inet_pton(AF_INET, v.c_str(), &addr) == 1;
  }
  std::size_t start = 0;
  while (start <= v.size()) {
    const std::size_t dot = std::min(v.find('.', start), v.size());
    const std::string label = v.substr(start, dot - start);
    if (label.empty() || label.size() > 63 || label.front() == '-' || label.back() == '-') {
      return false;
    }
    for (char c : label) {
      if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-') return false;
    }
    start = dot + 1;
  }
  return true;
}

RobotConfig parse_robot_config(const std::string& text, const std::string& base_dir) {
  const YAML::Node doc = load_yaml_document(text, "", "robot");
  if (!doc || !doc.IsMap()) throw ConfigError("robot: missing (the document is `robot: {...}`)");
  for (const auto& kv : doc) {
    const std::string key = kv.first.as<std::string>();
    if (key != "robot") throw ConfigError(key + ": unknown key (the document is `robot: {...}`)");
  }
  const Section root(doc["robot"], "robot",
                     {"arm", "base", "camera", "gripper", "objects", "hand_eye", "base_T_arm",
                      "task_table", "mission", "bring_up_timeout_s"});
  RobotConfig c;
  c.arm = parse_arm(root.required("arm"));
  c.base = parse_base(root.required("base"));
  c.camera = parse_camera(root.required("camera"), base_dir);
  c.gripper = parse_gripper(root.required("gripper"));
  c.objects = parse_objects(root.required("objects"), base_dir);
  const Section he(root.required("hand_eye"), "robot.hand_eye", {"flange_T_camera"});
  c.flange_T_camera = pose_of(he.required("flange_T_camera"), he.at("flange_T_camera"));
  // A wrist camera sits on the flange or the gripper, centimetres away: a bigger offset is a
  // calibration in millimetres or the inverse transform.
  require_within(c.flange_T_camera, he.at("flange_T_camera"), kMaxHandEyeOffsetM, "the camera is",
                 "from the flange");
  c.base_T_arm = pose_of(root.required("base_T_arm"), root.at("base_T_arm"));
  // The arm stands on the base's deck: within a robot's size of the base's origin.
  require_within(c.base_T_arm, root.at("base_T_arm"), kMaxBaseToArmM, "the arm is",
                 "from the base's origin");
  c.bring_up_timeout_s = root.number("bring_up_timeout_s", 0.1, 60.0, c.bring_up_timeout_s);
  c.task_table = parse_task_table(root.node("task_table"));
  require_cpus_here(c.task_table);
  c.mission = parse_mission(root.node("mission"));
  return c;
}

RobotConfig load_robot_config(const std::string& path) {
  return parse_robot_config(read_config_file(path, "--config"),
                            fs::path(path).parent_path().string());
}

nlohmann::json RobotConfig::to_json() const {
  const auto pose = [](const Eigen::Isometry3d& t) {
    std::vector<double> v;
    for (int r = 0; r < 4; ++r) {
      for (int k = 0; k < 4; ++k) v.push_back(t.matrix()(r, k));
    }
    return v;
  };
  nlohmann::json objs = nlohmann::json::array();
  for (const auto& o : objects) {
    objs.push_back({{"name", o.name},
                    {"template", o.template_path},
                    {"width_m", o.width_m},
                    {"height_m", o.height_m}});
  }
  nlohmann::json depth_registration_json = nullptr;
  if (camera.register_depth) {
    const RobotCameraConfig::DepthRegistration& d = camera.depth_registration;
    depth_registration_json = {
        {"width_px", d.width_px},
        {"height_px", d.height_px},
        {"intrinsics",
         {{"fx_px", d.fx_px}, {"fy_px", d.fy_px}, {"cx_px", d.cx_px}, {"cy_px", d.cy_px}}},
        {"colour_T_depth", pose(d.colour_T_depth)}};
  }
  return {{"arm",
           {{"model", arm.model},
            {"host", arm.host},
            {"port_offset", arm.port_offset},
            {"pc_host", arm.pc_host},
            {"listen_host", arm.listen_host},
            {"accept_from", arm.accept_from.empty() ? std::string("any") : arm.accept_from},
            {"headless", arm.headless},
            {"read_timeout_ms", arm.read_timeout_ms}}},
          {"base", {{"backend", base.backend}, {"can_interface", base.can_interface}}},
          {"camera",
           {{"backend", camera.backend},
            {"colour_device", camera.colour_device},
            {"depth_device", camera.depth_device},
            {"depth_unit_m", camera.depth_unit_m},
            {"max_skew_ms", camera.max_skew_ms},
            {"depth_registration", depth_registration_json},
            {"recorded_dir", camera.recorded_dir},
            {"loop", camera.loop},
            {"fps", camera.fps},
            {"width_px", camera.width_px},
            {"height_px", camera.height_px},
            {"intrinsics",
             {{"fx_px", camera.fx_px},
              {"fy_px", camera.fy_px},
              {"cx_px", camera.cx_px},
              {"cy_px", camera.cy_px}}}}},
          {"gripper",
           {{"backend", gripper.backend},
            {"port", gripper.port},
            {"baud", gripper.baud},
            {"slave_id", gripper.slave_id},
            {"simulated_object_width_m", gripper.simulated_object_width_m}}},
          {"objects", objs},
          {"hand_eye", {{"flange_T_camera", pose(flange_T_camera)}}},
          {"base_T_arm", pose(base_T_arm)},
          {"bring_up_timeout_s", bring_up_timeout_s},
          {"task_table",
           {{"name", task_table.name},
            {"cpus", task_table.cpus},
            {"fifo_priority", task_table.fifo_priority},
            {"lock_memory", task_table.lock_memory}}},
          {"mission",
           {{"drive_base", mission.drive_base},
            {"workstation_x_m", mission.workstation_x_m},
            {"workstation_y_m", mission.workstation_y_m},
            {"workstation_yaw_rad", mission.workstation_yaw_rad},
            {"observe_target_m", mission.observe_target_m},
            {"observe_stand_off_m", mission.observe_stand_off_m},
            {"stand_off_m", mission.stand_off_m},
            {"timeout_s", mission.timeout_s}}}};
}

}  // namespace labmm::firmware::config
