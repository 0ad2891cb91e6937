#pragma once
// SimCell: one simulated lab cell = one trial (a fresh world per trial). It composes the real
// simulated devices, each speaking its real protocol behind the hal interface the controller
// uses on the robot:
//   base_can()          the host end of an in-memory CAN bus; SimPumaBus's four drives on the other
//   ur_driver_streams() the driver's ends of the in-memory links to the UrEmulator
//   gripper_port()      SimRegisterPort (real RTU frames) to the SimulatedHande
//   camera()            SimRgbdCamera (FastPlaneRenderer) at the wrist, 30 Hz of sim time
// and steps them in lock-step with the physics from clock()'s step hook: every sub-step (1 ms by
// default) runs, in this order, the drives, the UR controller, the Hand-E, the physics, and the
// camera when a frame is due. Ground truth (truth()) is for scoring only, never the controller.
//
// Single-threaded: the executive that sleeps on clock() steps the world.
#include <array>
#include <cstdint>
#include <memory>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "labmm/core/runtime/hal/can_port.hpp"
#include "labmm/core/runtime/hal/register_port.hpp"
#include "labmm/core/runtime/hal/rgbd_source.hpp"
#include "labmm/core/runtime/virtual_clock.hpp"
#include "labmm/core/vision/camera_intrinsics.hpp"
#include "labmm/core/vision/synthetic_camera.hpp"
#include "labmm/drivers/can_wheels/base_config.hpp"
#include "labmm/drivers/sim/hande/hande_rtu_slave.hpp"
#include "labmm/drivers/sim/hande/sim_register_port.hpp"
#include "labmm/drivers/sim/hande/simulated_hande.hpp"
#include "labmm/drivers/sim/puma/sim_puma_bus.hpp"
#include "labmm/drivers/sim/ur_emulator/memory_link.hpp"
#include "labmm/drivers/sim/ur_emulator/ur_emulator.hpp"
#include "labmm/drivers/sim/world/cell_geometry.hpp"
#include "labmm/drivers/sim/world/cell_physics.hpp"
#include "labmm/drivers/sim/world/memory_can_bus.hpp"
#include "labmm/drivers/sim/world/scenario.hpp"
#include "labmm/drivers/sim/world/wrist_camera.hpp"
#include "labmm/drivers/ur/ur_driver.hpp"

namespace labmm::drivers::sim::world {

struct GroundTruth {  // for scoring only
  std::int64_t t_ns = 0;
  // camera = optical frame (x right, y down, z forward)
  Eigen::Isometry3d world_T_object = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d camera_T_object = Eigen::Isometry3d::Identity();
  double visible_fraction = 0.0;     // of the object's face, in the current camera image (0..1)
  bool occluded_by_gripper = false;  // the fingers/gripper hide part of the object from the camera
  double object_lift_m = 0.0;        // object height above where it rested before the grasp
  bool object_between_fingers = false;  // both fingers touch the object
  double base_x_m = 0.0;
  double base_y_m = 0.0;
  double base_yaw_rad = 0.0;
  std::array<double, 6> arm_q_rad{};
  double finger_opening_m = 0.0;
};

class SimCell {
 public:
  SimCell(const Scenario& scenario, std::uint64_t seed);
  ~SimCell();
  SimCell(const SimCell&) = delete;
  SimCell& operator=(const SimCell&) = delete;

  // Pass to VirtualExecutive as the world clock: its step hook steps devices + physics in
  // lock-step.
  core::runtime::VirtualClock& clock() { return clock_; }
  // Host end of the CAN bus (SimPumaBus on the other end).
  core::runtime::CanPort& base_can() { return can_.host(); }
  const drivers::can_wheels::BaseConfig& base_config() const { return base_config_; }
  // The driver's ends of the in-memory links to the UrEmulator (ports as MemoryLink's, which
  // are UrDriverConfig's defaults).
  drivers::ur::UrDriverStreams ur_driver_streams();
  // SimRegisterPort to the SimulatedHande (fingers from physics).
  core::runtime::RegisterPort& gripper_port() { return gripper_port_; }
  // A new frame every 1/fps of sim time.
  core::runtime::RgbdSource& camera() { return camera_.source(); }
  const core::vision::CameraIntrinsics& camera_intrinsics() const { return camera_.intrinsics(); }
  // The object's cover texture (what the controller is given as its template) and metric size.
  const cv::Mat& object_template_image() const { return camera_.template_image(); }
  double object_width_m() const { return scenario_.object.width_m; }
  double object_height_m() const { return scenario_.object.height_m; }
  // Hand-eye calibration (known exactly in sim).
  Eigen::Isometry3d flange_T_camera() const { return geometry_.flange_T_camera(); }
  // The arm's mount on the base.
  Eigen::Isometry3d base_T_arm() const { return geometry_.base_T_arm(); }
  GroundTruth truth() const;
  // Hash of every body's state (world determinism).
  std::uint64_t state_hash() const;
  const Scenario& scenario() const { return scenario_; }

  // --- for tests and tools (not the controller) ---
  std::int64_t world_ns() const { return world_ns_; }
  UrEmulator& ur_emulator() { return *emulator_; }
  puma::SimPumaBus& puma_bus() { return *puma_; }
  SimulatedHande& hande() { return hande_; }
  MemoryLink& ur_link() { return link_; }
  const CellGeometry& geometry() const { return geometry_; }
  // The engine (for tests: BulletPhysics' step counters).
  const CellPhysics& physics() const { return *physics_; }
  const SimRgbdCamera& synthetic_camera() const { return camera_.source(); }
  // Frames due so far (captured: their ground truth is known). The name predates render on
  // demand: a frame's pixels are rendered only when camera().try_next() reads it
  // (camera_renders() counts those).
  std::uint64_t frames_rendered() const { return frames_rendered_; }
  std::uint64_t camera_renders() const { return camera_.source().renders(); }
  // Steps the world to t_ns without an executive (what the clock's hook does).
  void step_to(std::int64_t t_ns);
  // Off: no frames are rendered (the physics-only figure of bench_sim).
  void set_camera_enabled(bool enabled) { camera_enabled_ = enabled; }

 private:
  void substep(std::int64_t t_ns);
  void capture(std::int64_t t_ns);
  Eigen::Isometry3d world_T_camera() const;
  Eigen::Isometry3d world_T_tcp() const;

  Scenario scenario_;
  std::uint64_t seed_;
  CellGeometry geometry_;
  core::runtime::VirtualClock clock_;
  std::int64_t dt_ns_;
  std::int64_t world_ns_ = 0;

  MemoryCanBus can_;
  drivers::can_wheels::BaseConfig base_config_;
  std::unique_ptr<puma::SimPumaBus> puma_;
  std::unique_ptr<CellPhysics> physics_;
  MemoryLink link_;
  std::unique_ptr<UrEmulator> emulator_;
  SimulatedHande hande_;
  HandeRtuSlave slave_;
  SimRegisterPort gripper_port_;

  WristCamera camera_;
  std::uint64_t next_frame_ = 0;
  std::int64_t next_frame_ns_ = 0;
  std::uint64_t frames_rendered_ = 0;
  bool camera_enabled_ = true;
};

}  // namespace labmm::drivers::sim::world
