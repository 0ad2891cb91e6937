#pragma once
// The bodies of a lab cell and how they move: the seam between SimCell (devices, clock, camera)
// and a physics engine. Two engines implement it: KinematicPhysics (an ideal arm, a base that
// integrates its wheel speeds, the book on its scripted path, fingers that stop at the book) and
// BulletPhysics (drivers/sim/world's Bullet world). SimCell advances it once per lock-step
// sub-step, after the devices, in a fixed order.
//
// It is also the arm's ArmPlant (the UR emulator hands it the commanded joint velocities every
// controller cycle) and the Hand-E's FingerContact (where closing fingers stop).
#include <cstdint>

#include <Eigen/Geometry>

#include "labmm/core/robot/mecanum_kinematics.hpp"
#include "labmm/drivers/sim/hande/simulated_hande.hpp"
#include "labmm/drivers/sim/ur_emulator/joint_model.hpp"

namespace labmm::drivers::sim::world {

// What the devices do to the bodies in one sub-step.
struct Actuation {
  core::robot::WheelSpeeds wheel_radps{};  // the drives' speeds (labmm order, + = forward)
  double finger_opening_m = 0.0;           // the Hand-E's commanded opening (its own model)
  double grip_force_n = 0.0;               // the force it closes with
  double finger_target_m = 0.0;            // the opening it was asked to go to
  double finger_speed_mps = 0.0;           // at this speed
  bool fingers_stopped_on_object = false;  // gOBJ = 2
};

struct BodyTruth {
  double base_x_m = 0.0;
  double base_y_m = 0.0;
  double base_yaw_rad = 0.0;
  Joints arm_q_rad{};
  Eigen::Isometry3d world_T_object = Eigen::Isometry3d::Identity();
  double object_lift_m = 0.0;
  bool object_between_fingers = false;
  double finger_opening_m = 0.0;
};

class CellPhysics : public ArmPlant, public FingerContact {
 public:
  // Advances the bodies to t_ns by dt_s.
  virtual void advance(std::int64_t t_ns, double dt_s, const Actuation& actuation) = 0;
  virtual BodyTruth truth() const = 0;
  // The arm's joints now (what the encoders read).
  virtual const Joints& arm_q() const = 0;
  virtual Eigen::Isometry3d world_T_base() const = 0;
  // Hash of every body's state (bit patterns), for determinism tests.
  virtual std::uint64_t state_hash() const = 0;
};

}  // namespace labmm::drivers::sim::world
