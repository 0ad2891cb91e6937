// `labmm detect`: find a planar template in one image (and its aligned depth) and print the
// homography, the corners and the object's pose in the camera optical frame.
//
//   labmm detect --template T.png --size "W H" --scene S.png
//                [--depth D.png --intrinsics K.yaml] [--json]
//
// Exit codes: 0 done (also when the object is absent: "detected": false), 2 bad input (the
// message names the argument or file; an image above 25 megapixels is refused before it is
// decoded, image_input.hpp). With --json, errors are a JSON document too.
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "commands/commands.hpp"
#include "commands/image_input.hpp"
#include "commands/json_error.hpp"
#include "config/yaml_document.hpp"
#include "labmm/core/vision/planar_detector.hpp"

namespace labmm::firmware {

namespace {

namespace vision = labmm::core::vision;

struct DetectArgs {
  std::string template_path;
  std::string size;
  std::string scene_path;
  std::string depth_path;
  std::string intrinsics_path;
  bool json = false;
};

// Bad input: the message names the argument; exit code 2.
struct BadInput : std::runtime_error {
  using std::runtime_error::runtime_error;
};

bool read_plain_intrinsics(const YAML::Node& n, vision::CameraIntrinsics& k) {
  if (!n["fx"] || !n["fy"] || !n["cx"] || !n["cy"]) {
    return false;
  }
  k.fx_px = n["fx"].as<double>();
  k.fy_px = n["fy"].as<double>();
  k.cx_px = n["cx"].as<double>();
  k.cy_px = n["cy"].as<double>();
  return true;
}

bool read_matrix_node(const YAML::Node& m, vision::CameraIntrinsics& k) {
  // OpenCV's form ({rows, cols, dt, data: [9]}), or a plain list of 9 or a 3×3 list.
  YAML::Node data = m.IsMap() ? m["data"] : m;
  std::vector<double> v;
  if (!data || !data.IsSequence()) {
    return false;
  }
  for (const auto& e : data) {
    if (e.IsSequence()) {
      for (const auto& x : e) {
        v.push_back(x.as<double>());
      }
    } else {
      v.push_back(e.as<double>());
    }
  }
  if (v.size() != 9) {
    return false;
  }
  k.fx_px = v[0];
  k.cx_px = v[2];
  k.fy_px = v[4];
  k.cy_px = v[5];
  return true;
}

vision::CameraIntrinsics read_intrinsics(const std::string& path) {
  // A directory or a device opens as a stream and fails deep in the readers: refused by name.
  try {
    config::read_config_file(path, "--intrinsics");
  } catch (const config::ConfigError& e) {
    throw BadInput(e.what());
  }
  vision::CameraIntrinsics k;
  bool ok = false;
  try {
    const YAML::Node root = YAML::LoadFile(path);
    ok = read_plain_intrinsics(root, k) ||
         (root["camera_matrix"] && read_matrix_node(root["camera_matrix"], k));
  } catch (const YAML::Exception&) {
    ok = false;  // OpenCV writes "%YAML:1.0", which yaml-cpp rejects; FileStorage reads it
  }
  if (!ok) {
    try {
      cv::FileStorage fs(path, cv::FileStorage::READ);
      if (fs.isOpened()) {
        cv::Mat m;
        fs["camera_matrix"] >> m;
        if (m.empty()) {
          fs["K"] >> m;
        }
        if (m.rows == 3 && m.cols == 3) {
          m.convertTo(m, CV_64F);
          k.fx_px = m.at<double>(0, 0);
          k.cx_px = m.at<double>(0, 2);
          k.fy_px = m.at<double>(1, 1);
          k.cy_px = m.at<double>(1, 2);
          ok = true;
        }
      }
    } catch (const cv::Exception&) {
      ok = false;
    }
  }
  if (!ok) {
    throw BadInput("--intrinsics '" + path + "': no fx, fy, cx, cy keys and no 3×3 camera_matrix");
  }
  if (!(std::isfinite(k.fx_px) && std::isfinite(k.fy_px) && k.fx_px > 0.0 && k.fy_px > 0.0) ||
      !std::isfinite(k.cx_px) || !std::isfinite(k.cy_px)) {
    throw BadInput("--intrinsics '" + path + "': focal lengths must be positive and finite");
  }
  return k;
}

std::pair<double, double> parse_size(const std::string& s) {
  std::istringstream in(s);
  double w = 0.0;
  double h = 0.0;
  std::string rest;
  if (!(in >> w >> h) || (in >> rest) || !std::isfinite(w) || !std::isfinite(h) || w <= 0.0 ||
      h <= 0.0) {
    throw BadInput("--size '" + s + "': expected two positive numbers \"W H\" in metres");
  }
  return {w, h};
}

cv::Mat load_image(const std::string& path, int flags, const char* option) {
  std::string error;
  cv::Mat image = image_input::load(path, flags, std::string(option) + " '" + path + "'", error);
  if (image.empty()) throw BadInput(error);
  return image;
}

nlohmann::json run_detect(const DetectArgs& a, std::string& summary) {
  const auto [w_m, h_m] = parse_size(a.size);
  const cv::Mat tpl_img = load_image(a.template_path, cv::IMREAD_GRAYSCALE, "--template");
  if (tpl_img.cols < 16 || tpl_img.rows < 16) {
    throw BadInput("--template '" + a.template_path + "': smaller than 16×16 pixels");
  }
  const cv::Mat scene = load_image(a.scene_path, cv::IMREAD_COLOR, "--scene");
  vision::FrameView frame;
  frame.image = scene;
  if (!a.depth_path.empty()) {
    if (a.intrinsics_path.empty()) {
      throw BadInput(
          "--depth needs --intrinsics (the depth is lifted with the camera's intrinsics)");
    }
    frame.depth = load_image(a.depth_path, cv::IMREAD_UNCHANGED | cv::IMREAD_ANYDEPTH, "--depth");
    if (frame.depth.type() != CV_16UC1) {
      throw BadInput("--depth '" + a.depth_path +
                     "': expected a 16-bit single-channel image (millimetres)");
    }
    if (frame.depth.size() != scene.size()) {
      throw BadInput("--depth '" + a.depth_path + "': size " + std::to_string(frame.depth.cols) +
                     "×" + std::to_string(frame.depth.rows) + " differs from the --scene size " +
                     std::to_string(scene.cols) + "×" + std::to_string(scene.rows));
    }
  }
  const bool have_k = !a.intrinsics_path.empty();
  if (have_k) {
    frame.camera = read_intrinsics(a.intrinsics_path);
  }
  frame.camera.width_px = scene.cols;
  frame.camera.height_px = scene.rows;

  vision::DetectorConfig config;
  // One image, no frame budget: detect on the full resolution (the cyclic task uses ½).
  config.detect_scale = 1.0;
  config.max_scene_features = 0;
  // Nor a known camera and working range: keep every template feature (the pruning assumes a
  // 640×480 camera at 0.25 m or more; a photo from any camera and distance may need them).
  config.min_feature_image_px = 0.0;
  config.pose = frame.depth.empty() ? vision::PoseMethod::kIppe : vision::PoseMethod::kAuto;
  vision::PlanarDetector detector(config);
  detector.add_template(vision::PlanarTemplate("template", tpl_img, w_m, h_m));
  // Latency of the detection itself (the template's features are built once, before).
  const auto t0 = std::chrono::steady_clock::now();
  const vision::Detection d = detector.detect(frame);
  const double latency_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();

  nlohmann::json j;
  j["detected"] = d.detected;
  j["H"] = nullptr;
  j["corners"] = nullptr;
  j["inliers"] = d.detected ? d.inliers : 0;
  j["pose"] = nullptr;
  if (d.detected) {
    nlohmann::json h = nlohmann::json::array();
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) {
        h.push_back(d.h(r, c));
      }
    }
    j["H"] = h;
    nlohmann::json corners = nlohmann::json::array();
    for (const auto& p : d.corners) {
      corners.push_back({p.x, p.y});
    }
    j["corners"] = corners;
    j["confidence"] = d.confidence;
    if (have_k && d.has_pose) {
      const auto q = d.pose.quaternion_xyzw();
      const auto rpy = d.pose.rpy_deg();
      const auto se = d.pose.source_euler_deg();
      j["pose"] = {
          {"t_m", {d.pose.t_m[0], d.pose.t_m[1], d.pose.t_m[2]}},
          {"q_xyzw", {q[0], q[1], q[2], q[3]}},
          {"rpy_deg", {rpy[0], rpy[1], rpy[2]}},
          {"source_euler_deg", {se[0], se[1], se[2]}},
          {"matrix_row_major", d.pose.matrix_row_major()},
          {"method", d.pose_method == vision::PoseMethod::kDepthPlane ? "depth_plane" : "ippe"}};
    }
  } else {
    j["reason"] = vision::to_string(d.gate);
  }
  j["latency_ms"] = latency_ms;
  char buf[256];
  if (d.detected) {
    std::snprintf(buf, sizeof(buf), "detected: %d inliers, confidence %.2f%s", d.inliers,
                  d.confidence, (have_k && d.has_pose) ? "" : " (no pose: give --intrinsics)");
    summary = buf;
    if (have_k && d.has_pose) {
      std::snprintf(buf, sizeof(buf), "\nt_m %.4f %.4f %.4f  rpy_deg %.2f %.2f %.2f", d.pose.t_m[0],
                    d.pose.t_m[1], d.pose.t_m[2], d.pose.rpy_deg()[0], d.pose.rpy_deg()[1],
                    d.pose.rpy_deg()[2]);
      summary += buf;
    }
  } else {
    summary = std::string("not detected (") + vision::to_string(d.gate) + ")";
  }
  return j;
}

}  // namespace

void add_detect_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<DetectArgs>();
  auto* cmd = app.add_subcommand(
      "detect", "Detect a planar template in an image; print its homography and pose");
  cmd->add_option("--template", args->template_path, "Template image (the object's cover)")
      ->required();
  cmd->add_option("--size", args->size,
                  "Metric width and height of the whole template image, \"W H\" in metres")
      ->required();
  cmd->add_option("--scene", args->scene_path, "Scene image")->required();
  cmd->add_option("--depth", args->depth_path,
                  "16-bit depth in millimetres aligned to the scene (0 = none)");
  cmd->add_option("--intrinsics", args->intrinsics_path,
                  "YAML with fx, fy, cx, cy or an OpenCV camera_matrix");
  cmd->add_flag("--json", args->json, "One JSON document on standard output");
  cmd->callback([args, &exit_code] {
    try {
      std::string summary;
      const nlohmann::json j = run_detect(*args, summary);
      if (args->json) {
        std::printf("%s\n", j.dump().c_str());
      } else {
        std::printf("%s\n", summary.c_str());
      }
      exit_code = 0;
    } catch (const BadInput& e) {
      std::fprintf(stderr, "labmm detect: %s\n", e.what());
      if (args->json) print_json_error("bad_input", e.what());
      exit_code = 2;
    } catch (const std::invalid_argument& e) {
      std::fprintf(stderr, "labmm detect: %s\n", e.what());
      if (args->json) print_json_error("bad_input", e.what());
      exit_code = 2;
    } catch (const cv::Exception& e) {
      std::fprintf(stderr, "labmm detect: OpenCV: %s\n", e.what());
      if (args->json) print_json_error("internal", std::string("OpenCV: ") + e.what());
      exit_code = 1;
    }
  });
}

}  // namespace labmm::firmware
