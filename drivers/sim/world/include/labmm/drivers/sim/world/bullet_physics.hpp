#pragma once
// The Bullet world of a lab cell (Debian's float64 Bullet, one thread, fixed dt, a fresh world per
// cell, bodies inserted in a fixed order). Bullet stays behind this header (pimpl), so nothing
// that includes SimCell sees it.
//
// Bodies: the floor; the table top and legs; the instruments (static boxes); the book (a box of
// the scenario's mass and friction: kinematic on its scripted path until the fingers first touch
// it, then dynamic); the robot as one btMultiBody: the Ridgeback (its fixed base, moved as a
// holonomic body by the body twist of the four wheel speeds under acceleration limits), the UR5e's
// six revolute links from core/robot's DH table (UR's link masses and centres of mass, inertias
// of cylinders, capsule colliders, velocity motors limited to the joints' torques that track the
// emulator's commanded velocity: the ArmPlant), the Hand-E's body, and two prismatic fingers
// (25 mm stroke each, force-limited motors at the commanded force, friction anchors).
// Where closing fingers stop (FingerContact) is the book's extent along their closing line, as in
// the kinematic engine; Bullet's fingers then squeeze it with the commanded force, and friction
// (Bullet multiplies the two coefficients) is what holds it when the arm lifts.
#include <memory>

#include "labmm/drivers/can_wheels/base_config.hpp"
#include "labmm/drivers/sim/world/cell_geometry.hpp"
#include "labmm/drivers/sim/world/cell_physics.hpp"

namespace labmm::drivers::sim::world {

struct BulletOptions {
  // Free motion (no robot link near anything, the book on its script or at rest) on the kinematic
  // path: the joints integrated as the solved step would move them, only collision detection run.
  // false: every sub-step is a full Bullet step (the reference the tests compare it with).
  bool kinematic_free_motion = true;
};

class BulletPhysics final : public CellPhysics {
 public:
  BulletPhysics(const Scenario& scenario, const CellGeometry& geometry,
                const can_wheels::BaseConfig& base, BulletOptions options = {});
  ~BulletPhysics() override;
  BulletPhysics(const BulletPhysics&) = delete;
  BulletPhysics& operator=(const BulletPhysics&) = delete;

  // ArmPlant: the commanded velocities become the joint motors' targets; q, qd are Bullet's.
  void step(const Joints& qd_cmd_rad_s, double dt_s, Joints& q_rad, Joints& qd_rad_s) override;
  // The Hand-E's body or a finger has a contact point with something that is not the robot.
  bool tool_in_contact() const override;
  // FingerContact
  double closing_contact_m(std::int64_t now_ns) const override;
  double opening_contact_m(std::int64_t now_ns) const override;
  // CellPhysics
  void advance(std::int64_t t_ns, double dt_s, const Actuation& actuation) override;
  BodyTruth truth() const override;
  const Joints& arm_q() const override;
  Eigen::Isometry3d world_T_base() const override;
  std::uint64_t state_hash() const override;

  // For tests: the flange as Bullet's multibody has it (checks the DH construction).
  Eigen::Isometry3d bullet_world_T_flange() const;
  // Each finger's travel from closed (m): the coupling keeps them equal.
  double finger_position_m(int finger) const;
  // Each finger touches the book (contact points in Bullet's manifolds).
  bool finger_touches_object(int finger) const;
  // Sub-steps taken so far on the free-motion path (joints integrated, only collision detection
  // run) and as full Bullet steps (see bullet_physics.cpp).
  std::uint64_t kinematic_steps() const;
  std::uint64_t dynamic_steps() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace labmm::drivers::sim::world
