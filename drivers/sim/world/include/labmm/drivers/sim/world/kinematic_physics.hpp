#pragma once
// The kinematic stand-in physics: an ideal arm (the joints integrate the commanded velocity, as
// UR's IdealPlant), a base that integrates the body twist of its four wheel speeds (core/robot's
// mecanum forward kinematics), the book on its scripted path until the gripper first touches it,
// and fingers that stop at the book's extent along their closing line. A book the fingers hold
// (both touch it, and friction × 2 × force carries its weight) moves rigidly with the TCP; let go,
// it drops flat onto whatever is below it. Fast and exact: the engine for tests of the wiring and
// for campaigns that do not need contact dynamics.
#include <cstdint>

#include "labmm/core/robot/mecanum_kinematics.hpp"
#include "labmm/drivers/sim/world/cell_geometry.hpp"
#include "labmm/drivers/sim/world/cell_physics.hpp"

namespace labmm::drivers::sim::world {

class KinematicPhysics final : public CellPhysics {
 public:
  KinematicPhysics(const Scenario& scenario, const CellGeometry& geometry,
                   const core::robot::MecanumGeometry& base_geometry);

  // ArmPlant
  void step(const Joints& qd_cmd_rad_s, double dt_s, Joints& q_rad, Joints& qd_rad_s) override;
  // FingerContact
  double closing_contact_m(std::int64_t now_ns) const override;
  double opening_contact_m(std::int64_t now_ns) const override;
  // CellPhysics
  void advance(std::int64_t t_ns, double dt_s, const Actuation& actuation) override;
  BodyTruth truth() const override;
  const Joints& arm_q() const override { return q_; }
  Eigen::Isometry3d world_T_base() const override { return CellGeometry::world_T_base(base_); }
  std::uint64_t state_hash() const override;

 private:
  void update_contact(double opening_m);

  const Scenario& scenario_;
  const CellGeometry& geometry_;
  core::robot::MecanumKinematics base_kinematics_;
  PlanarPose base_;
  core::robot::BaseTwist twist_;
  Joints q_{};
  Joints qd_{};
  Eigen::Isometry3d world_T_object_;
  Eigen::Isometry3d tcp_T_held_ = Eigen::Isometry3d::Identity();
  bool scripted_ = true;  // on its path until the fingers first touch it
  bool held_ = false;
  double rest_cover_z_ = 0.0;  // where the cover rested before the grasp
  double contact_m_ = 0.0;     // closing fingers stop at this opening (0: nothing)
  double chord_mid_m_ = 0.0;
  double opening_m_ = 0.0;
};

}  // namespace labmm::drivers::sim::world
