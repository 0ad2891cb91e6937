#include "config/scene_config.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>

#include "config/yaml_document.hpp"

namespace labmm::firmware::config {

namespace col = planners::collision;

namespace {

std::string where(const std::string& object, const std::string& key) {
  return "object '" + object + "': key '" + key + "'";
}

double number(const YAML::Node& node, const std::string& object, const std::string& key) {
  if (!node || !node.IsScalar()) {
    throw SceneError(where(object, key) + " must be a number");
  }
  double v = 0.0;
  try {
    v = node.as<double>();
  } catch (const YAML::Exception&) {
    throw SceneError(where(object, key) + " must be a number");
  }
  if (!std::isfinite(v)) {
    throw SceneError(where(object, key) + " must be finite");
  }
  return v;
}

std::string string_of(const YAML::Node& node, const std::string& object, const std::string& key) {
  if (!node.IsScalar()) {
    throw SceneError(where(object, key) + " must be a string");
  }
  return node.Scalar();
}

Eigen::Vector3d vec3(const YAML::Node& node, const std::string& object, const std::string& key) {
  if (!node || !node.IsSequence() || node.size() != 3) {
    throw SceneError(where(object, key) + " must be a list of 3 numbers");
  }
  return {number(node[0], object, key), number(node[1], object, key), number(node[2], object, key)};
}

// Pose from `center` (or `base`) and optional `rpy` (rad, fixed-axis roll-pitch-yaw).
Eigen::Isometry3d pose_of(const YAML::Node& obj, const std::string& name,
                          const char* position_key) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = vec3(obj[position_key], name, position_key);
  if (obj["rpy"]) {
    const Eigen::Vector3d rpy = vec3(obj["rpy"], name, "rpy");
    T.linear() = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                  Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                  Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
                     .toRotationMatrix();
  }
  return T;
}

}  // namespace

col::Scene parse_scene_yaml(const std::string& text) {
  YAML::Node root;
  try {
    root = load_yaml_document(text, "scene", "scene");  // one document, unique plain keys
  } catch (const ConfigError& e) {
    throw SceneError(e.what());
  }
  if (!root.IsMap()) {
    throw SceneError("scene: the document must be a map with key 'objects'");
  }
  col::Scene scene;
  scene.name = root["name"] ? string_of(root["name"], "scene", "name") : "scene";
  if (root["frame"] && string_of(root["frame"], "scene", "frame") != "dh_base") {
    throw SceneError("scene: key 'frame' must be dh_base (poses in the arm's DH base frame)");
  }
  const YAML::Node objects = root["objects"];
  if (!objects || !objects.IsSequence()) {
    throw SceneError("scene: key 'objects' must be a list");
  }
  int index = 0;
  for (const YAML::Node& obj : objects) {
    std::string name = std::to_string(index);  // unnamed objects are named by their index
    if (obj.IsMap() && obj["name"]) {
      name = string_of(obj["name"], name, "name");
    }
    ++index;
    if (!obj.IsMap() || !obj["type"]) {
      throw SceneError(where(name, "type") + " is required (box, frustum or mesh)");
    }
    const std::string type = string_of(obj["type"], name, "type");
    if (type == "box") {
      col::SceneObject box;
      box.name = name;
      box.kind = col::SceneObject::Kind::kBox;
      box.pose = pose_of(obj, name, "center");
      box.half_extents_m = 0.5 * vec3(obj["size"], name, "size");
      scene.objects.push_back(box);
    } else if (type == "frustum") {
      const int segments =
          obj["segments"] ? static_cast<int>(number(obj["segments"], name, "segments")) : 12;
      scene.objects.push_back(col::make_frustum_mesh(
          name, pose_of(obj, name, "base"), number(obj["bottom_radius"], name, "bottom_radius"),
          number(obj["top_radius"], name, "top_radius"), number(obj["height"], name, "height"),
          segments));
    } else if (type == "mesh") {
      col::SceneObject mesh;
      mesh.name = name;
      mesh.kind = col::SceneObject::Kind::kMesh;
      mesh.pose = pose_of(obj, name, "center");
      const YAML::Node vs = obj["vertices"];
      const YAML::Node ts = obj["triangles"];
      if (!vs || !vs.IsSequence() || !ts || !ts.IsSequence()) {
        throw SceneError(where(name, "vertices/triangles") + " must be lists");
      }
      for (const YAML::Node& v : vs) {
        mesh.vertices_m.push_back(vec3(v, name, "vertices"));
      }
      for (const YAML::Node& t : ts) {
        const Eigen::Vector3d idx = vec3(t, name, "triangles");
        mesh.triangles.push_back(
            {static_cast<int>(idx.x()), static_cast<int>(idx.y()), static_cast<int>(idx.z())});
      }
      scene.objects.push_back(std::move(mesh));
    } else {
      throw SceneError(where(name, "type") + ": unknown type '" + type +
                       "' (expected box, frustum or mesh)");
    }
  }
  const std::string problem = col::validate_scene(scene);
  if (!problem.empty()) {
    throw SceneError("scene: " + problem);
  }
  return scene;
}

col::Scene load_scene_file(const std::string& path) {
  std::string text;
  try {
    text = read_config_file(path, "--scene");
  } catch (const ConfigError& e) {
    throw SceneError(e.what());
  }
  try {
    return parse_scene_yaml(text);
  } catch (const SceneError& e) {
    throw SceneError("--scene " + path + ": " + e.what());
  }
}

}  // namespace labmm::firmware::config
