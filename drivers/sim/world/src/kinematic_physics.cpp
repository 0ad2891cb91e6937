#include "labmm/drivers/sim/world/kinematic_physics.hpp"

#include <cmath>

#include "labmm/drivers/sim/world/state_hasher.hpp"

namespace labmm::drivers::sim::world {

namespace {
constexpr double kContactToleranceM = 0.001;
}

KinematicPhysics::KinematicPhysics(const Scenario& scenario, const CellGeometry& geometry,
                                   const core::robot::MecanumGeometry& base_geometry)
    : scenario_(scenario), geometry_(geometry), base_kinematics_(base_geometry) {
  base_ = {scenario.robot.base_x_m, scenario.robot.base_y_m, scenario.robot.base_yaw_rad};
  q_ = scenario.robot.arm_q_rad;
  world_T_object_ = geometry.scripted_object_pose(0.0);
  rest_cover_z_ = world_T_object_.translation().z();
  opening_m_ = scenario.robot.gripper_opening_m;
}

void KinematicPhysics::step(const Joints& qd_cmd, double dt_s, Joints& q, Joints& qd) {
  for (std::size_t i = 0; i < 6; ++i) {
    q_[i] += qd_cmd[i] * dt_s;
    qd_[i] = qd_cmd[i];
  }
  q = q_;
  qd = qd_;
}

double KinematicPhysics::closing_contact_m(std::int64_t) const {
  return contact_m_;
}
double KinematicPhysics::opening_contact_m(std::int64_t) const {
  return 0.0;
}

void KinematicPhysics::update_contact(double opening_m) {
  const Eigen::Isometry3d world_T_tcp =
      geometry_.world_T_flange(world_T_base(), q_) * geometry_.flange_T_tcp();
  double s0 = 0.0;
  double s1 = 0.0;
  contact_m_ = 0.0;
  if (geometry_.closing_chord(world_T_tcp.inverse() * world_T_object_, s0, s1)) {
    const double half = opening_m * 0.5 + kContactToleranceM;
    // Between the fingers (not cut by one of them): they close onto it.
    if (s0 >= -half && s1 <= half && s1 - s0 > kContactToleranceM) {
      contact_m_ = s1 - s0;
      chord_mid_m_ = 0.5 * (s0 + s1);
    }
  }
}

void KinematicPhysics::advance(std::int64_t t_ns, double dt_s, const Actuation& a) {
  // Base: the body twist of the wheel speeds, integrated at the mid-point heading.
  twist_ = base_kinematics_.twist(a.wheel_radps);
  const double yaw_mid = base_.yaw_rad + 0.5 * twist_.omega_radps * dt_s;
  base_.x_m += (twist_.vx_mps * std::cos(yaw_mid) - twist_.vy_mps * std::sin(yaw_mid)) * dt_s;
  base_.y_m += (twist_.vx_mps * std::sin(yaw_mid) + twist_.vy_mps * std::cos(yaw_mid)) * dt_s;
  base_.yaw_rad += twist_.omega_radps * dt_s;

  opening_m_ = a.finger_opening_m;
  const Eigen::Isometry3d world_T_tcp =
      geometry_.world_T_flange(world_T_base(), q_) * geometry_.flange_T_tcp();
  if (held_) {
    world_T_object_ = world_T_tcp * tcp_T_held_;
    const double g = scenario_.physics.gravity_mps2;
    const bool carries =
        2.0 * scenario_.object.friction * a.grip_force_n >= scenario_.object.mass_kg * g;
    if (opening_m_ > contact_m_ + kContactToleranceM || !carries) {
      held_ = false;  // let go (or it slipped out): it drops flat onto what is below
      const Eigen::Vector3d p = world_T_object_.translation();
      const Eigen::Vector3d x = world_T_object_.linear().col(0);
      const double yaw = std::atan2(x.y(), x.x());
      world_T_object_ = Eigen::Isometry3d::Identity();
      world_T_object_.linear() =
          Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      world_T_object_.translation() =
          Eigen::Vector3d(p.x(), p.y(), geometry_.resting_cover_z(p.x(), p.y()));
      rest_cover_z_ = world_T_object_.translation().z();
    }
    return;
  }
  if (scripted_) {
    world_T_object_ = geometry_.scripted_object_pose(static_cast<double>(t_ns) * 1e-9);
    rest_cover_z_ = world_T_object_.translation().z();
  }
  update_contact(opening_m_);
  if (contact_m_ > 0.0 && opening_m_ <= contact_m_ + kContactToleranceM) {
    scripted_ = false;  // touched: the script lets go of it
    const double g = scenario_.physics.gravity_mps2;
    if (a.fingers_stopped_on_object &&
        2.0 * scenario_.object.friction * a.grip_force_n >= scenario_.object.mass_kg * g) {
      // Coupled fingers centre the object between them, then it moves with the hand.
      const Eigen::Vector3d shift = world_T_tcp.linear().col(1) * (-chord_mid_m_);
      world_T_object_.pretranslate(shift);
      tcp_T_held_ = world_T_tcp.inverse() * world_T_object_;
      chord_mid_m_ = 0.0;
      held_ = true;
    }
  }
}

BodyTruth KinematicPhysics::truth() const {
  BodyTruth t;
  t.base_x_m = base_.x_m;
  t.base_y_m = base_.y_m;
  t.base_yaw_rad = base_.yaw_rad;
  t.arm_q_rad = q_;
  t.world_T_object = world_T_object_;
  t.object_lift_m = world_T_object_.translation().z() - rest_cover_z_;
  t.object_between_fingers = held_;
  t.finger_opening_m = opening_m_;
  return t;
}

std::uint64_t KinematicPhysics::state_hash() const {
  StateHasher h;
  h.add(base_.x_m);
  h.add(base_.y_m);
  h.add(base_.yaw_rad);
  h.add(twist_.vx_mps);
  h.add(twist_.vy_mps);
  h.add(twist_.omega_radps);
  for (std::size_t i = 0; i < 6; ++i) {
    h.add(q_[i]);
    h.add(qd_[i]);
  }
  const Eigen::Matrix4d& m = world_T_object_.matrix();
  for (int i = 0; i < 16; ++i) {
    h.add(m.data()[i]);
  }
  h.add(held_);
  h.add(scripted_);
  h.add(opening_m_);
  return h.value();
}

}  // namespace labmm::drivers::sim::world
