#include "labmm/planners/collision/scene.hpp"

#include <cmath>

namespace labmm::planners::collision {

SceneObject make_box(std::string name, const Eigen::Vector3d& center_m,
                     const Eigen::Vector3d& size_m) {
  SceneObject obj;
  obj.name = std::move(name);
  obj.kind = SceneObject::Kind::kBox;
  obj.pose = Eigen::Isometry3d::Identity();
  obj.pose.translation() = center_m;
  obj.half_extents_m = 0.5 * size_m;
  return obj;
}

SceneObject make_frustum_mesh(std::string name, const Eigen::Isometry3d& pose,
                              double bottom_radius_m, double top_radius_m, double height_m,
                              int segments) {
  SceneObject obj;
  obj.name = std::move(name);
  obj.kind = SceneObject::Kind::kMesh;
  obj.pose = pose;
  const int n = segments < 3 ? 3 : segments;
  constexpr double kTwoPi = 6.283185307179586;
  for (int ring = 0; ring < 2; ++ring) {
    const double r = ring == 0 ? bottom_radius_m : top_radius_m;
    const double z = ring == 0 ? 0.0 : height_m;
    for (int i = 0; i < n; ++i) {
      const double a = kTwoPi * i / n;
      obj.vertices_m.emplace_back(r * std::cos(a), r * std::sin(a), z);
    }
  }
  const int bottom_centre = 2 * n;
  const int top_centre = 2 * n + 1;
  obj.vertices_m.emplace_back(0.0, 0.0, 0.0);
  obj.vertices_m.emplace_back(0.0, 0.0, height_m);
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    obj.triangles.push_back({i, j, n + j});
    obj.triangles.push_back({i, n + j, n + i});
    obj.triangles.push_back({bottom_centre, j, i});
    obj.triangles.push_back({top_centre, n + i, n + j});
  }
  return obj;
}

Scene default_lab_scene() {
  // World frame = the arm's DH base, on the Ridgeback's top plate 0.45 m above the floor, so the
  // 0.75 m table top is at z = 0.30. Keep in step with tests/data/planners/lab_scene.yaml.
  Scene s;
  s.name = "lab";
  auto& o = s.objects;
  o.push_back(make_box("floor", {0.0, 0.0, -0.47}, {4.0, 4.0, 0.04}));
  o.push_back(make_box("ridgeback", {0.0, 0.0, -0.23}, {0.96, 0.79, 0.44}));
  o.push_back(make_box("table_top", {0.85, -0.10, 0.28}, {0.70, 1.20, 0.04}));
  for (double x : {0.53, 1.17}) {
    for (double y : {-0.67, 0.47}) {
      o.push_back(make_box("table_leg", {x, y, -0.095}, {0.05, 0.05, 0.71}));
    }
  }
  // Shelf on the robot's left, compartments open towards the robot (-y).
  o.push_back(make_box("shelf_bottom", {0.20, 0.70, -0.02}, {0.60, 0.36, 0.04}));
  o.push_back(make_box("shelf_middle", {0.20, 0.70, 0.36}, {0.60, 0.36, 0.03}));
  o.push_back(make_box("shelf_top", {0.20, 0.70, 0.74}, {0.60, 0.36, 0.03}));
  o.push_back(make_box("shelf_back", {0.20, 0.895, 0.36}, {0.60, 0.03, 0.80}));
  o.push_back(make_box("shelf_side_left", {-0.115, 0.70, 0.36}, {0.03, 0.36, 0.80}));
  o.push_back(make_box("shelf_side_right", {0.515, 0.70, 0.36}, {0.03, 0.36, 0.80}));
  // Instruments on the table.
  o.push_back(make_box("balance", {0.62, -0.38, 0.37}, {0.22, 0.20, 0.14}));
  o.push_back(make_box("hotplate_stirrer", {0.66, 0.34, 0.35}, {0.18, 0.18, 0.10}));
  o.push_back(make_box("vial_rack", {0.95, 0.05, 0.33}, {0.12, 0.30, 0.06}));
  Eigen::Isometry3d flask = Eigen::Isometry3d::Identity();
  flask.translation() = Eigen::Vector3d(0.90, -0.25, 0.30);
  o.push_back(make_frustum_mesh("flask", flask, 0.07, 0.02, 0.22, 12));
  return s;
}

std::string validate_scene(const Scene& scene) {
  for (const SceneObject& obj : scene.objects) {
    if (!obj.pose.matrix().allFinite()) {
      return "object '" + obj.name + "': pose is not finite";
    }
    if (obj.kind == SceneObject::Kind::kBox) {
      if (!(obj.half_extents_m.array() > 0.0).all() || !obj.half_extents_m.allFinite()) {
        return "object '" + obj.name + "': size must be positive";
      }
    } else {
      if (obj.vertices_m.size() < 3 || obj.triangles.empty()) {
        return "object '" + obj.name + "': a mesh needs at least 3 vertices and 1 triangle";
      }
      const int n = static_cast<int>(obj.vertices_m.size());
      for (const auto& t : obj.triangles) {
        for (int i : t) {
          if (i < 0 || i >= n) {
            return "object '" + obj.name + "': triangle index out of range";
          }
        }
      }
    }
  }
  return "";
}

}  // namespace labmm::planners::collision
