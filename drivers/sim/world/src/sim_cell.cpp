#include "labmm/drivers/sim/world/sim_cell.hpp"

#include <cmath>
#include <stdexcept>

#include "labmm/drivers/gripper/hande_registers.hpp"
#include "labmm/drivers/sim/world/bullet_physics.hpp"
#include "labmm/drivers/sim/world/kinematic_physics.hpp"
#include "labmm/drivers/sim/world/state_hasher.hpp"

namespace labmm::drivers::sim::world {

namespace {

SimulatedHandeConfig hande_config(const Scenario& s) {
  SimulatedHandeConfig c;
  c.initial_opening_m = s.robot.gripper_opening_m;
  return c;
}

std::int64_t substep_ns(const Scenario& s) {
  const auto ns = static_cast<std::int64_t>(std::llround(s.physics.dt_s * 1e9));
  if (ns <= 0) {
    throw std::invalid_argument("sim: physics.dt_s must be positive");
  }
  return ns;
}

std::unique_ptr<CellPhysics> make_physics(const Scenario& s, const CellGeometry& g,
                                          const can_wheels::BaseConfig& base) {
  switch (s.physics.engine) {
    case PhysicsEngine::kKinematic:
      return std::make_unique<KinematicPhysics>(s, g, base.geometry);
    case PhysicsEngine::kBullet:
      return std::make_unique<BulletPhysics>(s, g, base);
  }
  return nullptr;
}

}  // namespace

SimCell::SimCell(const Scenario& scenario, std::uint64_t seed)
    : scenario_(scenario),
      seed_(seed),
      geometry_(scenario_),
      clock_(0),
      dt_ns_(substep_ns(scenario_)),
      puma_(std::make_unique<puma::SimPumaBus>(can_.devices(), base_config_)),
      physics_(make_physics(scenario_, geometry_, base_config_)),
      hande_(hande_config(scenario_)),
      slave_(hande_, gripper::HandeConfig{}.slave_id),
      gripper_port_(slave_),
      camera_(scenario_, geometry_, seed) {
  UrEmulatorConfig ur;
  ur.model = ArmModel::kUr5e;
  ur.start_running = scenario_.robot.arm_powered;
  emulator_ = std::make_unique<UrEmulator>(ur, link_.emulator_streams(), physics_.get());
  emulator_->model().set_q(scenario_.robot.arm_q_rad);
  hande_.set_contact(physics_.get());

  // The world at t = 0: devices started, the first frame rendered.
  puma_->step(0);
  emulator_->step(0);
  hande_.step(0);
  capture(0);
  clock_.set_step_hook([this](std::int64_t, std::int64_t to_ns) { step_to(to_ns); });
}

SimCell::~SimCell() = default;

drivers::ur::UrDriverStreams SimCell::ur_driver_streams() {
  return {link_.rtde.client(),          link_.primary.client(),    link_.dashboard.client(),
          link_.reverse.server(),       link_.trajectory.server(), link_.script_command.server(),
          &link_.script_sender.server()};
}

void SimCell::step_to(std::int64_t t_ns) {
  while (world_ns_ + dt_ns_ <= t_ns) {
    world_ns_ += dt_ns_;
    substep(world_ns_);
  }
}

void SimCell::substep(std::int64_t t_ns) {
  // Fixed order: drives, UR controller (which moves the arm through the plant), Hand-E, bodies,
  // camera.
  puma_->step(t_ns);
  emulator_->step(t_ns);
  hande_.step(t_ns);
  Actuation a;
  a.wheel_radps = puma_->wheel_speeds_radps();
  a.finger_opening_m = hande_.opening_m();
  a.grip_force_n = gripper::byte_to_force(gripper::HandeConfig{}, hande_.command().force);
  a.fingers_stopped_on_object = hande_.status().obj == 2;
  const bool moving = hande_.status().sta == gripper::kStaActivated && hande_.command().go_to;
  a.finger_target_m =
      moving ? gripper::byte_to_opening(gripper::HandeConfig{}, hande_.command().position)
             : a.finger_opening_m;
  a.finger_speed_mps = gripper::byte_to_speed(gripper::HandeConfig{}, hande_.command().speed);
  physics_->advance(t_ns, static_cast<double>(dt_ns_) * 1e-9, a);
  if (camera_enabled_ && t_ns >= next_frame_ns_) {
    capture(t_ns);
  }
}

Eigen::Isometry3d SimCell::world_T_tcp() const {
  return geometry_.world_T_flange(physics_->world_T_base(), physics_->arm_q()) *
         geometry_.flange_T_tcp();
}

Eigen::Isometry3d SimCell::world_T_camera() const {
  return geometry_.world_T_flange(physics_->world_T_base(), physics_->arm_q()) *
         geometry_.flange_T_camera();
}

void SimCell::capture(std::int64_t t_ns) {
  const BodyTruth b = physics_->truth();
  WristCamera::Pose pose{world_T_camera(), b.world_T_object, world_T_tcp(), b.finger_opening_m,
                         static_cast<double>(t_ns) * 1e-9};
  camera_.capture(pose, t_ns);
  ++frames_rendered_;
  // Frame k is due at k / fps, on the sub-step grid (the first sub-step at or after it).
  ++next_frame_;
  const auto due = static_cast<std::int64_t>(
      std::llround(static_cast<double>(next_frame_) * 1e9 / scenario_.camera.fps));
  next_frame_ns_ = (due + dt_ns_ - 1) / dt_ns_ * dt_ns_;
}

GroundTruth SimCell::truth() const {
  const BodyTruth b = physics_->truth();
  GroundTruth g;
  g.t_ns = world_ns_;
  g.world_T_object = b.world_T_object;
  g.camera_T_object = world_T_camera().inverse() * b.world_T_object;
  g.visible_fraction = camera_.visible_fraction();
  g.occluded_by_gripper = camera_.occluded_by_gripper();
  g.object_lift_m = b.object_lift_m;
  g.object_between_fingers = b.object_between_fingers;
  g.base_x_m = b.base_x_m;
  g.base_y_m = b.base_y_m;
  g.base_yaw_rad = b.base_yaw_rad;
  g.arm_q_rad = b.arm_q_rad;
  g.finger_opening_m = b.finger_opening_m;
  return g;
}

std::uint64_t SimCell::state_hash() const {
  StateHasher h;
  h.add(static_cast<std::uint64_t>(world_ns_));
  h.add(physics_->state_hash());
  h.add(hande_.opening_m());
  for (std::size_t i = 0; i < 4; ++i) {
    h.add(puma_->drive(i).motor_rpm());
    h.add(puma_->drive(i).motor_rev());
  }
  h.add(static_cast<std::uint64_t>(frames_rendered_));
  // What the camera's newest capture recorded (view poses, stamp, noise seed): its frame's
  // pixels are a function of it, and hashing it renders nothing.
  h.add(camera_.source().capture_hash());
  return h.value();
}

}  // namespace labmm::drivers::sim::world
