#include "config/scenario_file.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>

#include "config/yaml_document.hpp"
#include "labmm/core/vision/image_files.hpp"

namespace labmm::firmware::config {

namespace sw = drivers::sim::world;

namespace {

std::string fmt(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  std::string s(buf);
  if (s.find_first_of(".eEn") == std::string::npos) {
    s += ".0";
  }
  return s;
}

// One YAML map under a key path. Every read marks its key; finish() rejects the rest.
class MapReader {
 public:
  MapReader(const YAML::Node& node, std::string path) : node_(node), path_(std::move(path)) {
    if (!node_.IsMap()) {
      throw ConfigError(path_ + ": must be a map");
    }
  }

  std::string key_path(const std::string& key) const { return path_ + "." + key; }

  YAML::Node take(const std::string& key) {
    seen_.insert(key);
    return node_[key];
  }

  void number(const std::string& key, double& out, double lo, double hi) {
    const YAML::Node n = take(key);
    if (!n) return;
    out = scalar_number(n, key_path(key));
    check(key_path(key), out, lo, hi);
  }
  void integer(const std::string& key, int& out, int lo, int hi) {
    const YAML::Node n = take(key);
    if (!n) return;
    const double v = scalar_number(n, key_path(key));
    if (v != std::floor(v)) {
      throw ConfigError(key_path(key) + ": " + fmt(v) + " is not an integer");
    }
    check(key_path(key), v, lo, hi);
    out = static_cast<int>(v);
  }
  void unsigned64(const std::string& key, std::uint64_t& out) {
    const YAML::Node n = take(key);
    if (!n) return;
    try {
      out = n.as<std::uint64_t>();
    } catch (const YAML::Exception&) {
      throw ConfigError(key_path(key) + ": expected an unsigned integer");
    }
  }
  void boolean(const std::string& key, bool& out) {
    const YAML::Node n = take(key);
    if (!n) return;
    try {
      out = n.as<bool>();
    } catch (const YAML::Exception&) {
      throw ConfigError(key_path(key) + ": expected true or false");
    }
  }
  void text(const std::string& key, std::string& out) {
    const YAML::Node n = take(key);
    if (!n) return;
    if (!n.IsScalar()) {
      throw ConfigError(key_path(key) + ": expected a string");
    }
    out = n.as<std::string>();
  }
  // [min, max] within [lo, hi], min <= max.
  void range(const std::string& key, sw::Range& out, double lo, double hi) {
    const YAML::Node n = take(key);
    if (!n) return;
    const std::string p = key_path(key);
    if (!n.IsSequence() || n.size() != 2) {
      throw ConfigError(p + ": expected [min, max]");
    }
    out.min = scalar_number(n[0], p + "[0]");
    out.max = scalar_number(n[1], p + "[1]");
    check(p + "[0]", out.min, lo, hi);
    check(p + "[1]", out.max, lo, hi);
    if (out.min > out.max) {
      throw ConfigError(p + ": min " + fmt(out.min) + " is above max " + fmt(out.max));
    }
  }

  void finish() const {
    for (auto it = node_.begin(); it != node_.end(); ++it) {
      const std::string k = it->first.as<std::string>();
      if (seen_.count(k) == 0) {
        throw ConfigError(key_path(k) + ": unknown key");
      }
    }
  }

  static double scalar_number(const YAML::Node& n, const std::string& p) {
    if (!n.IsScalar()) {
      throw ConfigError(p + ": expected a number");
    }
    double v = 0.0;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      throw ConfigError(p + ": expected a number, got '" + n.Scalar() + "'");
    }
    if (!std::isfinite(v)) {
      throw ConfigError(p + ": must be finite");
    }
    return v;
  }
  static void check(const std::string& p, double v, double lo, double hi) {
    if (v < lo || v > hi) {
      throw ConfigError(p + ": " + fmt(v) + " is outside [" + fmt(lo) + ", " + fmt(hi) + "]");
    }
  }

 private:
  YAML::Node node_;
  std::string path_;
  std::set<std::string> seen_;
};

constexpr double kPi = 3.14159265358979323846;
constexpr double kBig = 100.0;  // metres: anything in a lab cell
constexpr std::size_t kMaxInstruments = 64;
constexpr std::size_t kMaxDistractors = 32;
constexpr std::size_t kMaxWaypoints = 1024;

// Textures are opencv-doc's example images, by file name (docs/sim.md): one that is not
// installed would fail every trial when its world is built, so it is refused here.
void require_texture(const std::string& key_path, const std::string& name) {
  namespace fs = std::filesystem;
  const fs::path file = fs::path(core::vision::kOpenCvDocData) / name;
  std::error_code ec;
  const bool plain = fs::is_regular_file(file, ec);
  const bool packed = fs::is_regular_file(file.string() + ".gz", ec);
  if (name.empty() || name.find("..") != std::string::npos || (!plain && !packed)) {
    throw ConfigError(key_path + ": texture '" + name + "' is not an image in " +
                      core::vision::kOpenCvDocData);
  }
}

// A list of at most `max_items` maps under `key`, each read by `read(reader, item)`. The bound
// keeps the world's build time (a Bullet body and a rendered plane per item) to what a lab cell
// needs, and refuses a runaway list at load time instead of minutes into the trial.
template <typename T, typename F>
void list(MapReader& parent, const std::string& key, std::vector<T>& out, std::size_t max_items,
          F read) {
  const YAML::Node n = parent.take(key);
  if (!n) return;
  const std::string p = parent.key_path(key);
  if (!n.IsSequence()) {
    throw ConfigError(p + ": expected a list");
  }
  if (n.size() > max_items) {
    throw ConfigError(p + ": " + std::to_string(n.size()) + " items, at most " +
                      std::to_string(max_items));
  }
  out.clear();
  for (std::size_t i = 0; i < n.size(); ++i) {
    MapReader r(n[i], p + "[" + std::to_string(i) + "]");
    T item{};
    read(r, item);
    r.finish();
    out.push_back(item);
  }
}

template <typename F>
void section(MapReader& parent, const std::string& key, F read) {
  const YAML::Node n = parent.take(key);
  if (!n) return;
  MapReader r(n, parent.key_path(key));
  read(r);
  r.finish();
}

void read_box(MapReader& r, sw::BoxSpec& b) {
  r.text("name", b.name);
  r.number("x_m", b.x_m, -kBig, kBig);
  r.number("y_m", b.y_m, -kBig, kBig);
  r.number("z_m", b.z_m, -kBig, kBig);
  r.number("yaw_rad", b.yaw_rad, -2 * kPi, 2 * kPi);
  r.number("size_x_m", b.size_x_m, 0.001, 10.0);
  r.number("size_y_m", b.size_y_m, 0.001, 10.0);
  r.number("size_z_m", b.size_z_m, 0.001, 10.0);
}

void read_camera(MapReader& r, sw::CameraSpec& c) {
  r.number("fx_px", c.fx_px, 1.0, 1e5);
  r.number("fy_px", c.fy_px, 1.0, 1e5);
  r.number("cx_px", c.cx_px, 0.0, 1e4);
  r.number("cy_px", c.cy_px, 0.0, 1e4);
  r.integer("width_px", c.width_px, 16, 4096);
  r.integer("height_px", c.height_px, 16, 4096);
  // The principal point lies inside the image (whichever of the keys the file sets).
  MapReader::check(r.key_path("cx_px"), c.cx_px, 0.0, c.width_px);
  MapReader::check(r.key_path("cy_px"), c.cy_px, 0.0, c.height_px);
  r.number("fps", c.fps, 1.0, 120.0);
  r.number("mount_x_m", c.mount_x_m, -0.5, 0.5);
  r.number("mount_y_m", c.mount_y_m, -0.5, 0.5);
  r.number("mount_z_m", c.mount_z_m, -0.5, 0.5);
  r.number("tilt_rad", c.tilt_rad, -kPi / 2, kPi / 2);
  r.integer("supersample", c.supersample, 1, 7);
  if (c.supersample % 2 == 0) {
    throw ConfigError(r.key_path("supersample") + ": " + std::to_string(c.supersample) +
                      " must be odd (pixel centres on samples)");
  }
  r.number("blur_sigma_px", c.blur_sigma_px, 0.0, 10.0);
  r.number("gain", c.gain, 0.1, 5.0);
  r.number("bias", c.bias, -128.0, 128.0);
  r.number("vignetting", c.vignetting, 0.0, 1.0);
  r.number("read_noise_dn", c.read_noise_dn, 0.0, 50.0);
  r.number("shot_noise_gain", c.shot_noise_gain, 0.0, 10.0);
  r.boolean("depth_noise", c.depth_noise);
  r.number("depth_subpixel", c.depth_subpixel, 0.0, 1.0);
  r.number("depth_dropout", c.depth_dropout, 0.0, 1.0);
  r.integer("depth_edge_band_px", c.depth_edge_band_px, 0, 20);
  r.number("depth_scale_bias", c.depth_scale_bias, -0.1, 0.1);
}

void read_robot(MapReader& r, sw::RobotSpec& s) {
  r.number("base_x_m", s.base_x_m, -kBig, kBig);
  r.number("base_y_m", s.base_y_m, -kBig, kBig);
  r.number("base_yaw_rad", s.base_yaw_rad, -2 * kPi, 2 * kPi);
  r.number("mount_x_m", s.mount_x_m, -1.0, 1.0);
  r.number("mount_y_m", s.mount_y_m, -1.0, 1.0);
  r.number("mount_z_m", s.mount_z_m, 0.0, 2.0);
  const YAML::Node q = r.take("arm_q_rad");
  if (q) {
    const std::string p = r.key_path("arm_q_rad");
    if (!q.IsSequence() || q.size() != 6) {
      throw ConfigError(p + ": expected a list of 6 joint angles");
    }
    for (std::size_t i = 0; i < 6; ++i) {
      const std::string pi = p + "[" + std::to_string(i) + "]";
      s.arm_q_rad[i] = MapReader::scalar_number(q[i], pi);
      MapReader::check(pi, s.arm_q_rad[i], -2 * kPi, 2 * kPi);
    }
  }
  r.boolean("arm_powered", s.arm_powered);
  r.number("gripper_opening_m", s.gripper_opening_m, 0.0, 0.05);
}

void read_randomization(MapReader& r, sw::RandomizationSpec& z) {
  r.range("object_dx_m", z.object_dx_m, -0.5, 0.5);
  r.range("object_dy_m", z.object_dy_m, -0.5, 0.5);
  r.range("object_dyaw_rad", z.object_dyaw_rad, -kPi, kPi);
  r.range("mass_kg", z.mass_kg, 0.3, 1.0);
  r.range("friction", z.friction, 0.1, 1.5);
  r.range("motion_scale", z.motion_scale, 0.0, 3.0);
  r.range("motion_time_scale", z.motion_time_scale, 0.1, 10.0);
  r.range("gain", z.gain, 0.1, 5.0);
  r.range("bias", z.bias, -128.0, 128.0);
  r.range("blur_sigma_px", z.blur_sigma_px, 0.0, 10.0);
  r.range("read_noise_dn", z.read_noise_dn, 0.0, 50.0);
  r.range("depth_dropout", z.depth_dropout, 0.0, 1.0);
  r.integer("max_distractors", z.max_distractors, 0, 16);
  r.number("occlusion_probability", z.occlusion_probability, 0.0, 1.0);
  r.range("occlusion_fraction", z.occlusion_fraction, 0.0, 1.0);
}

sw::Scenario read_scenario(const YAML::Node& root) {
  sw::Scenario s;
  MapReader r(root, "scenario");
  r.text("name", s.name);
  r.unsigned64("seed", s.seed);
  r.number("duration_s", s.duration_s, 0.001, 3600.0);
  section(r, "table", [&](MapReader& t) {
    t.number("x_m", s.table.x_m, -kBig, kBig);
    t.number("y_m", s.table.y_m, -kBig, kBig);
    t.number("size_x_m", s.table.size_x_m, 0.1, 10.0);
    t.number("size_y_m", s.table.size_y_m, 0.1, 10.0);
    t.number("height_m", s.table.height_m, 0.1, 2.0);
    t.number("top_thickness_m", s.table.top_thickness_m, 0.005, 0.2);
  });
  list(r, "instruments", s.instruments, kMaxInstruments, read_box);
  section(r, "object", [&](MapReader& o) {
    o.text("texture", s.object.texture);
    require_texture(o.key_path("texture"), s.object.texture);
    o.number("width_m", s.object.width_m, 0.02, 1.0);
    o.number("height_m", s.object.height_m, 0.02, 1.0);
    o.number("thickness_m", s.object.thickness_m, 0.002, 0.05);
    o.number("mass_kg", s.object.mass_kg, 0.3, 1.0);
    o.number("friction", s.object.friction, 0.1, 1.5);
    o.number("x_m", s.object.x_m, -kBig, kBig);
    o.number("y_m", s.object.y_m, -kBig, kBig);
    o.number("yaw_rad", s.object.yaw_rad, -2 * kPi, 2 * kPi);
  });
  section(r, "motion", [&](MapReader& m) {
    list(m, "waypoints", s.motion.waypoints, kMaxWaypoints, [](MapReader& w, sw::Waypoint& p) {
      w.number("t_s", p.t_s, 0.0, 3600.0);
      w.number("dx_m", p.dx_m, -2.0, 2.0);
      w.number("dy_m", p.dy_m, -2.0, 2.0);
      w.number("dyaw_rad", p.dyaw_rad, -kPi, kPi);
    });
    for (std::size_t i = 1; i < s.motion.waypoints.size(); ++i) {
      if (s.motion.waypoints[i].t_s <= s.motion.waypoints[i - 1].t_s) {
        throw ConfigError(m.key_path("waypoints[" + std::to_string(i) + "].t_s") + ": " +
                          fmt(s.motion.waypoints[i].t_s) + " is not after the previous point's " +
                          fmt(s.motion.waypoints[i - 1].t_s));
      }
    }
  });
  list(r, "distractors", s.distractors, kMaxDistractors, [](MapReader& d, sw::DistractorSpec& p) {
    d.text("texture", p.texture);
    require_texture(d.key_path("texture"), p.texture);
    d.number("x_m", p.x_m, -kBig, kBig);
    d.number("y_m", p.y_m, -kBig, kBig);
    d.number("yaw_rad", p.yaw_rad, -2 * kPi, 2 * kPi);
    d.number("width_m", p.width_m, 0.01, 2.0);
    d.number("height_m", p.height_m, 0.01, 2.0);
  });
  section(r, "occluder", [&](MapReader& o) {
    o.number("start_s", s.occluder.start_s, 0.0, 3600.0);
    o.number("end_s", s.occluder.end_s, 0.0, 3600.0);
    o.number("fraction", s.occluder.fraction, 0.0, 1.0);
    o.number("height_above_m", s.occluder.height_above_m, 0.005, 1.0);
    o.text("texture", s.occluder.texture);
    require_texture(o.key_path("texture"), s.occluder.texture);
  });
  section(r, "camera", [&](MapReader& c) { read_camera(c, s.camera); });
  section(r, "robot", [&](MapReader& b) { read_robot(b, s.robot); });
  section(r, "physics", [&](MapReader& p) {
    const YAML::Node e = p.take("engine");
    if (e) {
      const std::string v = e.IsScalar() ? e.as<std::string>() : "";
      if (v == "kinematic") {
        s.physics.engine = sw::PhysicsEngine::kKinematic;
      } else if (v == "bullet") {
        s.physics.engine = sw::PhysicsEngine::kBullet;
      } else {
        throw ConfigError(p.key_path("engine") + ": '" + v + "' is not kinematic or bullet");
      }
    }
    p.number("dt_s", s.physics.dt_s, 0.0001, 0.005);
    p.integer("solver_iterations", s.physics.solver_iterations, 10, 1000);
    p.number("gravity_mps2", s.physics.gravity_mps2, 0.0, 20.0);
  });
  section(r, "randomization", [&](MapReader& z) { read_randomization(z, s.randomization); });
  r.finish();
  return s;
}

}  // namespace

sw::Scenario parse_scenario_yaml(const std::string& text) {
  const YAML::Node root = load_yaml_document(text, "scenario", "scenario");
  if (!root || root.IsNull()) {
    return sw::Scenario{};  // an empty file: the default scene
  }
  return read_scenario(root);
}

sw::Scenario load_scenario(const std::string& path) {
  return parse_scenario_yaml(read_config_file(path, "--scenario"));
}

}  // namespace labmm::firmware::config
