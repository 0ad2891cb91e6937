#pragma once
// The cell's wrist RGB-D camera: a SimRgbdCamera (FastPlaneRenderer) over the cell's textured
// planes (the table top, the instruments' faces, distractor photos, the book's cover and edges, an
// occluding sheet, the Hand-E's fingers), re-posed before every frame, plus the ground truth of
// each frame (how much of the cover is visible, whether the fingers hide part of it).
//
// The textures are opencv-doc photos (the cover, distractors, occluder) and flat colours with a
// faint procedural grain (table, instruments, fingers) so that only the photos carry features.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "labmm/core/vision/render_scene.hpp"
#include "labmm/drivers/sim/world/cell_geometry.hpp"
#include "labmm/drivers/sim/world/fast_sensor_noise.hpp"
#include "labmm/drivers/sim/world/scenario.hpp"
#include "labmm/drivers/sim/world/sim_rgbd_camera.hpp"
#include "labmm/drivers/sim/world/visibility_truth.hpp"

namespace labmm::drivers::sim::world {

class WristCamera {
 public:
  static constexpr int kObjectId = 1;
  static constexpr int kFingerId = 2;  // both fingers
  static constexpr int kOccluderId = 3;

  // The sensor-noise levels this camera runs FastSensorNoise with for a scenario's camera (its
  // photometric and depth models; the depth imager's focal length and baseline are the
  // renderer's DepthModel's).
  static NoiseLevels noise_levels(const CameraSpec& c);

  // Throws std::runtime_error naming a texture that cannot be read.
  WristCamera(const Scenario& scenario, const CellGeometry& geometry, std::uint64_t seed);

  struct Pose {
    Eigen::Isometry3d world_T_camera;
    Eigen::Isometry3d world_T_object;
    Eigen::Isometry3d world_T_tcp;
    double finger_opening_m;
    double t_s;  // for the occluder's window
  };
  void capture(const Pose& pose, std::int64_t stamp_ns);

  SimRgbdCamera& source() { return *camera_; }
  const SimRgbdCamera& source() const { return *camera_; }
  const core::vision::CameraIntrinsics& intrinsics() const { return intrinsics_; }
  const cv::Mat& template_image() const { return template_; }
  // Of the last capture, from its geometry (VisibilityTruth), whether or not it is rendered.
  double visible_fraction() const { return visible_fraction_; }
  bool occluded_by_gripper() const { return occluded_by_gripper_; }

 private:
  enum class Body : std::uint8_t { kObject, kTcp };
  struct Attached {
    std::size_t plane;
    Body body;
    Eigen::Isometry3d local;  // plane frame in the body's frame
    int finger_side = 0;      // ±1: the finger's plane moves with the opening
  };
  void add_plane(const cv::Mat& texture, double width_m, double height_m,
                 const Eigen::Isometry3d& world_T_plane, int id);
  void add_box_faces(const BoxSpec& box, const cv::Mat& top, const cv::Mat& side);
  void add_attached(const cv::Mat& texture, double width_m, double height_m, Body body,
                    const Eigen::Isometry3d& local, int id, int finger_side = 0);
  void update_truth(const Pose& pose);

  const Scenario& scenario_;
  const CellGeometry& geometry_;
  core::vision::CameraIntrinsics intrinsics_;
  cv::Mat template_;
  core::vision::RenderScene scene_;
  std::vector<Attached> attached_;
  std::size_t occluder_plane_ = 0;
  std::size_t cover_plane_ = 0;
  double occluder_width_m_ = 0.0;
  std::unique_ptr<FastSensorNoise> noise_;
  std::unique_ptr<SimRgbdCamera> camera_;
  VisibilityTruth truth_;
  double visible_fraction_ = 0.0;
  bool occluded_by_gripper_ = false;
};

}  // namespace labmm::drivers::sim::world
