#pragma once
// A simulated lab cell as plain data: layout, the book and its scripted motion, the camera and
// its noise, the robot's start, the physics settings and the randomisation ranges of a campaign.
// The default value of Scenario IS the embedded default scene (docs/scenarios/default.yaml
// spells out the same values; a test checks that they load to an equal Scenario).
//
// Frames: world = the lab floor, z up; the base starts at its origin. The book's frame is the
// cover's (PlanarTemplate's): origin at the centre of the top face, x along the texture's
// columns, y up the texture, z out of the cover. Its rest pose lies on the table top.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace labmm::drivers::sim::world {

// A uniform range [min, max]; min == max is a fixed value.
struct Range {
  double min = 0.0;
  double max = 0.0;
  bool operator==(const Range&) const = default;
};

struct TableSpec {
  double x_m = 0.85;  // centre of the top (world)
  double y_m = -0.10;
  double size_x_m = 0.70;
  double size_y_m = 1.20;
  double height_m = 0.75;  // of the top surface above the floor
  double top_thickness_m = 0.04;
  bool operator==(const TableSpec&) const = default;
};

// A lab instrument standing on the table (or the floor): a box, axis-aligned up to its yaw.
struct BoxSpec {
  std::string name;
  double x_m = 0.0;  // centre of the box (world)
  double y_m = 0.0;
  double z_m = 0.0;
  double yaw_rad = 0.0;
  double size_x_m = 0.1;
  double size_y_m = 0.1;
  double size_z_m = 0.1;
  bool operator==(const BoxSpec&) const = default;
};

// The book: a textured box. Its cover texture is an image of Debian's opencv-doc (cropped to
// the cover's aspect), which is also the controller's template.
struct ObjectSpec {
  std::string texture = "graf1.png";
  double width_m = 0.24;   // along its x
  double height_m = 0.17;  // along its y
  double thickness_m = 0.03;
  double mass_kg = 0.6;
  double friction = 0.6;
  // Rest pose of the cover's centre on the table top (world x, y; yaw of its x axis). The
  // default puts the near long edge 6 cm over the table's front edge, so the fingers can close
  // on the book's thickness while the table supports it.
  double x_m = 0.525;
  double y_m = -0.10;
  double yaw_rad = -1.5707963267948966;
  bool operator==(const ObjectSpec&) const = default;
};

// One point of the book's scripted path: an offset from the rest pose at time t_s. Between
// points the offset moves with a smooth (C1) blend; after the last one it stays. The script
// runs until the gripper first touches the book.
struct Waypoint {
  double t_s = 0.0;
  double dx_m = 0.0;
  double dy_m = 0.0;
  double dyaw_rad = 0.0;
  bool operator==(const Waypoint&) const = default;
};

struct MotionSpec {
  std::vector<Waypoint> waypoints{
      {0.0, 0.0, 0.15, 0.2}, {2.0, 0.0, 0.15, 0.2}, {5.0, 0.0, 0.05, -0.1}, {8.0, 0.0, 0.0, 0.0}};
  bool operator==(const MotionSpec&) const = default;
};

// A flat photo lying on the table (clutter for the detector).
struct DistractorSpec {
  std::string texture;
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;
  double width_m = 0.15;
  double height_m = 0.10;
  bool operator==(const DistractorSpec&) const = default;
};

// A sheet held over part of the book for a while (a hand, a sheet of paper): it hides
// `fraction` of the cover's width, from its -x side, between start_s and end_s.
struct OccluderSpec {
  double start_s = 0.0;
  double end_s = 0.0;  // end_s <= start_s: no occluder
  double fraction = 0.3;
  double height_above_m = 0.06;
  std::string texture = "pic1.png";
  bool operator==(const OccluderSpec&) const = default;
};

// The wrist RGB-D camera (RealSense D435-class, robot_facts.md) and its noise models.
struct CameraSpec {
  double fx_px = 615.0;
  double fy_px = 615.0;
  double cx_px = 320.0;
  double cy_px = 240.0;
  int width_px = 640;
  int height_px = 480;
  double fps = 30.0;
  // Mount: optical centre in the flange frame, the optical axis along the flange's z turned
  // by tilt_rad towards the tool axis (about the flange's y); image x = flange y.
  double mount_x_m = 0.055;
  double mount_y_m = 0.0;
  double mount_z_m = 0.03;
  double tilt_rad = 0.21;
  int supersample = 1;  // colour samples per pixel per axis (odd)
  // Photometric model (core/vision PhotometricModel; lighting = gain and bias).
  double blur_sigma_px = 0.6;
  double gain = 1.0;
  double bias = 0.0;
  double vignetting = 0.15;
  double read_noise_dn = 2.0;
  double shot_noise_gain = 0.05;
  // Depth model (core/vision DepthModel).
  bool depth_noise = true;
  double depth_subpixel = 0.08;
  double depth_dropout = 0.01;
  int depth_edge_band_px = 1;
  double depth_scale_bias = 0.0;
  bool operator==(const CameraSpec&) const = default;
};

struct RobotSpec {
  double base_x_m = 0.0;
  double base_y_m = 0.0;
  double base_yaw_rad = 0.0;
  // The arm's DH base on the top plate, from the base's footprint (0.45 m: planners' lab scene).
  double mount_x_m = 0.0;
  double mount_y_m = 0.0;
  double mount_z_m = 0.45;
  // Start joints: the camera 0.45 m above the middle of the book's path, looking straight down.
  std::array<double, 6> arm_q_rad{2.7811, -1.4135, 0.5678, -0.9220, -1.4972, -1.9240};
  bool arm_powered = true;          // the controller starts powered on, brakes released
  double gripper_opening_m = 0.05;  // the Hand-E starts unactivated, as a real one does
  bool operator==(const RobotSpec&) const = default;
};

enum class PhysicsEngine : std::uint8_t { kKinematic, kBullet };

struct PhysicsSpec {
  PhysicsEngine engine = PhysicsEngine::kBullet;
  double dt_s = 0.001;  // the lock-step sub-step (devices and physics)
  int solver_iterations = 50;
  double gravity_mps2 = 9.81;
  bool operator==(const PhysicsSpec&) const = default;
};

// What sample_trial() draws (campaigns). Offsets are added to the scenario's values; scales
// multiply them.
struct RandomizationSpec {
  Range object_dx_m{-0.02, 0.02};
  Range object_dy_m{-0.10, 0.10};
  Range object_dyaw_rad{-0.35, 0.35};
  Range mass_kg{0.3, 1.0};
  Range friction{0.4, 0.8};
  Range motion_scale{0.5, 1.5};       // multiplies the path's offsets
  Range motion_time_scale{0.8, 1.5};  // stretches the path's times
  Range gain{0.7, 1.3};               // lighting
  Range bias{-20.0, 20.0};
  Range blur_sigma_px{0.3, 1.2};
  Range read_noise_dn{1.0, 4.0};
  Range depth_dropout{0.0, 0.03};
  int max_distractors = 3;
  double occlusion_probability = 0.25;
  Range occlusion_fraction{0.1, 0.3};
  bool operator==(const RandomizationSpec&) const = default;
};

struct Scenario {
  std::string name = "default";
  std::uint64_t seed = 1;  // the noise seed when a run names none
  double duration_s = 30.0;
  TableSpec table;
  std::vector<BoxSpec> instruments{
      {"balance", 0.62, -0.38, 0.82, 0.0, 0.22, 0.20, 0.14},
      {"hotplate_stirrer", 0.66, 0.34, 0.80, 0.0, 0.18, 0.18, 0.10},
      {"vial_rack", 0.95, 0.05, 0.78, 0.0, 0.12, 0.30, 0.06},
  };
  ObjectSpec object;
  MotionSpec motion;
  std::vector<DistractorSpec> distractors{{"messi5.jpg", 0.80, -0.15, 0.3, 0.16, 0.10},
                                          {"fruits.jpg", 0.75, 0.15, -0.2, 0.14, 0.11}};
  OccluderSpec occluder;
  CameraSpec camera;
  RobotSpec robot;
  PhysicsSpec physics;
  RandomizationSpec randomization;
  bool operator==(const Scenario&) const = default;
};

// The embedded default scene (== Scenario{}).
Scenario default_scenario();

// Draws one trial from the scenario's randomisation ranges (object pose and motion, mass and
// friction, lighting, blur, noise, distractors, occlusion). Same (scenario, seed) -> same trial.
// The textures of drawn distractors come from opencv-doc's photos that no object uses.
Scenario sample_trial(const Scenario& base, std::uint64_t seed);

// Photos a trial may scatter as distractors (disjoint from the book covers).
const std::vector<std::string>& distractor_textures();

}  // namespace labmm::drivers::sim::world
