#pragma once
// The static scene as plain data: boxes and triangle meshes with their poses in the world frame
// (the arm's DH base frame). planners/ does no file I/O: the command or configuration layer
// parses the scene file and hands this struct in.
#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace labmm::planners::collision {

struct SceneObject {
  enum class Kind { kBox, kMesh };
  std::string name;
  Kind kind = Kind::kBox;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();    // T_world_object
  Eigen::Vector3d half_extents_m = Eigen::Vector3d::Zero();  // kBox
  std::vector<Eigen::Vector3d> vertices_m;                   // kMesh, object frame
  std::vector<std::array<int, 3>> triangles;                 // kMesh, indices into vertices_m
};

struct Scene {
  std::string name;
  std::vector<SceneObject> objects;
};

// A box object named `name` centred at `center_m` (axis-aligned) with full `size_m`.
SceneObject make_box(std::string name, const Eigen::Vector3d& center_m,
                     const Eigen::Vector3d& size_m);

// A convex frustum (a flask, a bottle, a beaker) as a triangle mesh: a `segments`-gon of radius
// bottom_radius_m at z = 0 narrowing to top_radius_m at z = height_m, in the object frame.
SceneObject make_frustum_mesh(std::string name, const Eigen::Isometry3d& pose,
                              double bottom_radius_m, double top_radius_m, double height_m,
                              int segments);

// The default lab scene, the same as tests/data/planners/lab_scene.yaml: a table 0.75 m high in
// front of the robot, a shelf with two compartments beside it, and instruments on the table.
// Used by tests and the benchmark so that they do not need file I/O.
Scene default_lab_scene();

// Checks a scene for values the model cannot use; returns "" or a message naming the object.
std::string validate_scene(const Scene& scene);

}  // namespace labmm::planners::collision
