#include "labmm/drivers/sim/world/bullet_physics.hpp"

#include <btBulletDynamicsCommon.h>

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyGearConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointLimitConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointMotor.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "labmm/core/robot/mecanum_kinematics.hpp"
#include "labmm/drivers/sim/world/state_hasher.hpp"

// Debian ships Bullet in two builds; labmm links bullet-float64 (BT_USE_DOUBLE_PRECISION from its
// pkg-config file). A float build here would silently lose the determinism and the precision.
static_assert(sizeof(btScalar) == sizeof(double), "labmm needs Bullet's float64 build");

namespace labmm::drivers::sim::world {

namespace {

constexpr int kEnv = 1;
constexpr int kRobot = 2;
constexpr int kObject = 4;
constexpr int kFinger = 8;
constexpr int kArmLinks = 6;
constexpr int kFingerLinks = 2;
constexpr double kFingerMassKg = 0.05;
constexpr double kGripperMassKg = 1.0;   // Hand-E, about 1 kg (robot_facts.md)
constexpr double kGripperComM = 0.06;    // along the flange's z
constexpr double kFingerFriction = 1.0;  // Bullet multiplies: the book's μ decides
constexpr double kTableFriction = 0.5;
constexpr double kBaseAccelMps2 = 1.5;  // the Ridgeback's acceleration limits
constexpr double kBaseAngAccelRadps2 = 3.0;
constexpr double kContactToleranceM = 0.001;
constexpr double kFloorHalfSizeM = 50.0;
constexpr double kFloorHalfThicknessM = 0.5;
// Solver iterations while no robot link (arm, Hand-E, fingers) and no free book has a contact
// point (Bullet adds one within its contact-breaking distance, i.e. shortly before a touch): then
// the solver's rows are only the arm's and fingers' motors, limits and gear, and they need fewer
// iterations than the 50 (scenario.physics.solver_iterations) a squeezed book does. How few:
// with too few the velocity motors go soft against gravity. Commanded zero velocity for 2 s
// (bullet_arm_test, open loop), the shoulder sags 0.13 mrad at 50, 0.86 at 30, 2.4 at 20 and
// 8 mrad at 10 iterations (odd counts are worse: 3 mrad at 25); 30 keeps the test's 2 mrad.
// The controller's position loop closes through these angles, so the mission is unaffected
// either way (campaign of 8: 7/8 at 10, 20 and 50).
constexpr int kFreeSolverIterations = 30;
// The free book counts as at rest (and stops being stepped while no robot link is near it) after
// this many sub-steps below these speeds: a book lying on the table after a drop.
constexpr int kBookRestSteps = 200;
constexpr double kBookRestSpeedMps = 0.002;
constexpr double kBookRestSpinRadps = 0.02;
constexpr double kFingerStrokeM = 0.025;
constexpr double kHeldHysteresisM = 0.002;
constexpr double kGearRatio = -1.0;  // Bullet: q̇A = −ratio·q̇B; −1 = equal travel
// UR5e joint torque limits (base, shoulder, elbow 150 N·m; wrists 28 N·m).
constexpr std::array<double, 6> kJointTorqueNm{150.0, 150.0, 150.0, 28.0, 28.0, 28.0};
constexpr std::array<double, 6> kLinkMassKg{3.761, 8.058, 2.846, 1.37, 1.3, 0.365};
constexpr std::array<std::array<double, 3>, 6> kLinkComM{{{0.0, -0.02561, 0.00193},
                                                          {0.2125, 0.0, 0.11336},
                                                          {0.15, 0.0, 0.0265},
                                                          {0.0, -0.0018, 0.01634},
                                                          {0.0, 0.0018, 0.01634},
                                                          {0.0, 0.0, -0.001159}}};
constexpr std::array<double, 6> kLinkRadiusM{0.075, 0.060, 0.050, 0.045, 0.045, 0.045};

btVector3 bt(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}
Eigen::Vector3d eig(const btVector3& v) {
  return {v.x(), v.y(), v.z()};
}

btTransform bt(const Eigen::Isometry3d& t) {
  const Eigen::Matrix3d& r = t.linear();
  btMatrix3x3 m(r(0, 0), r(0, 1), r(0, 2), r(1, 0), r(1, 1), r(1, 2), r(2, 0), r(2, 1), r(2, 2));
  return btTransform(m, bt(Eigen::Vector3d(t.translation())));
}

Eigen::Isometry3d eig(const btTransform& t) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  const btMatrix3x3& m = t.getBasis();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      out.linear()(i, j) = m[i][j];
    }
  }
  out.translation() = eig(t.getOrigin());
  return out;
}

Eigen::Matrix3d rot_x(double a) {
  return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).toRotationMatrix();
}

// Inertia of a solid cylinder of mass m, radius r, length l along axis `axis` (0 x, 2 z).
btVector3 cylinder_inertia(double m, double r, double l, int axis) {
  const double along = 0.5 * m * r * r;
  const double across = m * (3.0 * r * r + l * l) / 12.0;
  return axis == 0 ? btVector3(along, across, across) : btVector3(across, across, along);
}

}  // namespace

struct BulletPhysics::Impl {
  Impl(const Scenario& s, const CellGeometry& g, const can_wheels::BaseConfig& base)
      : scenario(s), geometry(g), kinematics(base.geometry) {}

  const Scenario& scenario;
  const CellGeometry& geometry;
  BulletOptions options;
  core::robot::MecanumKinematics kinematics;

  // Declared in construction order; destroyed in reverse (constraints and bodies first).
  btDefaultCollisionConfiguration collision_config;
  btCollisionDispatcher dispatcher{&collision_config};
  btDbvtBroadphase broadphase;
  btMultiBodyConstraintSolver solver;
  std::unique_ptr<btMultiBodyDynamicsWorld> world;
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btMotionState>> motion_states;
  std::vector<std::unique_ptr<btRigidBody>> statics;
  std::unique_ptr<btRigidBody> book;
  std::unique_ptr<btMultiBody> robot;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders;
  std::vector<std::unique_ptr<btMultiBodyConstraint>> constraints;
  std::array<btMultiBodyJointMotor*, 6> arm_motors{};
  std::array<btMultiBodyJointMotor*, 2> finger_motors{};
  std::array<btMultiBodyLinkCollider*, 2> finger_colliders{};
  std::array<Eigen::Vector3d, 6> com{};  // each arm link's COM in its pivot frame

  PlanarPose base_pose;
  core::robot::BaseTwist base_twist;
  Joints qd_cmd{};
  std::array<double, 2> finger_qd_target{};
  Joints q{};
  Joints qd{};
  bool scripted = true;
  bool held = false;
  double rest_cover_z = 0.0;
  double contact_m = 0.0;
  double latched_contact_m = 0.0;
  double opening_m = 0.0;
  // What the last step left in contact (see classify_contacts): a robot link (arm, Hand-E,
  // fingers) with any contact point, and whether the book is one of those contacts or is free
  // and still moving. The first step is a dynamic one with the full iterations.
  bool robot_in_contact = true;
  bool book_in_play = true;
  int book_rest_steps = 0;
  std::uint64_t kinematic_steps = 0;
  // Per arm joint, a bound over every posture on Σ m·r of what it carries (for the
  // velocity-product torques; see motors_reach_targets), and the arm's reach.
  std::array<double, 6> mass_moment_bound{};
  double reach_bound_m = 0.0;
  std::array<double, kArmLinks + kFingerLinks> link_mass{};
  std::array<double, kArmLinks + kFingerLinks> link_inertia_trace{};
  std::uint64_t dynamic_steps = 0;
  btAlignedObjectArray<btQuaternion> scratch_q;  // updateCollisionObjectWorldTransforms' buffers
  btAlignedObjectArray<btVector3> scratch_v;

  btCollisionShape* keep(std::unique_ptr<btCollisionShape> s) {
    shapes.push_back(std::move(s));
    return shapes.back().get();
  }

  void add_static_box(const Eigen::Vector3d& centre, const Eigen::Vector3d& size, double yaw) {
    btCollisionShape* shape = keep(std::make_unique<btBoxShape>(bt(Eigen::Vector3d(size * 0.5))));
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    t.translation() = centre;
    motion_states.push_back(std::make_unique<btDefaultMotionState>(bt(t)));
    btRigidBody::btRigidBodyConstructionInfo info(0.0, motion_states.back().get(), shape);
    info.m_friction = kTableFriction;
    statics.push_back(std::make_unique<btRigidBody>(info));
    world->addRigidBody(statics.back().get(), kEnv, kRobot | kObject | kFinger);
  }

  Eigen::Isometry3d world_T_dhbase() const {
    return CellGeometry::world_T_base(base_pose) * geometry.base_T_arm();
  }

  void place_robot_base() {
    const Eigen::Isometry3d t = world_T_dhbase();
    robot->setBasePos(bt(Eigen::Vector3d(t.translation())));
    const Eigen::Quaterniond rot(t.linear());
    robot->setWorldToBaseRot(btQuaternion(rot.x(), rot.y(), rot.z(), rot.w()).inverse());
    const double c = std::cos(base_pose.yaw_rad);
    const double s = std::sin(base_pose.yaw_rad);
    robot->setBaseVel(btVector3(base_twist.vx_mps * c - base_twist.vy_mps * s,
                                base_twist.vx_mps * s + base_twist.vy_mps * c, 0.0));
    robot->setBaseOmega(btVector3(0.0, 0.0, base_twist.omega_radps));
  }

  btMultiBodyLinkCollider* add_collider(int link, btCollisionShape* shape, int group, int mask,
                                        double friction) {
    colliders.push_back(std::make_unique<btMultiBodyLinkCollider>(robot.get(), link));
    btMultiBodyLinkCollider* c = colliders.back().get();
    c->setCollisionShape(shape);
    c->setFriction(friction);
    c->setCollisionFlags(c->getCollisionFlags() | btCollisionObject::CF_HAS_FRICTION_ANCHOR);
    world->addCollisionObject(c, group, mask);
    if (link < 0) {
      robot->setBaseCollider(c);
    } else {
      robot->getLink(link).m_collider = c;
    }
    return c;
  }

  // A capsule from a to b (pivot frame) in a compound centred on the link's COM.
  void add_capsule(btCompoundShape* compound, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                   double radius, const Eigen::Vector3d& com_m) {
    const Eigen::Vector3d d = b - a;
    const double len = d.norm();
    btCollisionShape* cap = keep(std::make_unique<btCapsuleShape>(radius, std::max(len, 1e-3)));
    // btCapsuleShape runs along its y axis.
    const Eigen::Quaterniond along = Eigen::Quaterniond::FromTwoVectors(
        Eigen::Vector3d::UnitY(), len > 1e-9 ? Eigen::Vector3d(d / len) : Eigen::Vector3d::UnitY());
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = along.toRotationMatrix();
    t.translation() = 0.5 * (a + b) - com_m;
    compound->addChildShape(bt(t), cap);
  }

  void build_robot() {
    const core::robot::DhParams& dh = geometry.arm().dh;
    robot = std::make_unique<btMultiBody>(kArmLinks + kFingerLinks, 1.0, btVector3(1, 1, 1),
                                          /*fixedBase=*/true, /*canSleep=*/false);
    robot->setHasSelfCollision(false);
    robot->setLinearDamping(0.0);
    robot->setAngularDamping(0.0);
    // COM of each link in its pivot frame: (a, 0, d) + Rx(α)·c, c in the DH link frame.
    for (int j = 0; j < kArmLinks; ++j) {
      const auto k = static_cast<std::size_t>(j);
      com[k] = Eigen::Vector3d(dh.a_m[k], 0.0, dh.d_m[k]) +
               rot_x(dh.alpha_rad[k]) *
                   Eigen::Vector3d(kLinkComM[k][0], kLinkComM[k][1], kLinkComM[k][2]);
    }
    // The gripper's mass rides on link 6.
    const Eigen::Vector3d gripper_com(0.0, 0.0, dh.d_m[5] + kGripperComM);
    const double m6 = kLinkMassKg[5] + kGripperMassKg;
    com[5] = (kLinkMassKg[5] * com[5] + kGripperMassKg * gripper_com) / m6;
    for (int j = 0; j < kArmLinks; ++j) {
      const auto k = static_cast<std::size_t>(j);
      const double mass = j == 5 ? m6 : kLinkMassKg[k];
      const bool along_x = j == 1 || j == 2;  // upper arm and forearm lie along their DH x
      const double len = along_x ? std::abs(dh.a_m[k]) : std::max(0.12, std::abs(dh.d_m[k]));
      const btVector3 inertia = cylinder_inertia(mass, kLinkRadiusM[k], len, along_x ? 0 : 2);
      Eigen::Vector3d pivot = Eigen::Vector3d::Zero();
      Eigen::Matrix3d rot = Eigen::Matrix3d::Identity();
      if (j > 0) {
        pivot = Eigen::Vector3d(dh.a_m[k - 1], 0.0, dh.d_m[k - 1]) - com[k - 1];
        rot = rot_x(dh.alpha_rad[k - 1]);
      }
      // Bullet wants the rotation taking parent-frame vectors into this frame (at q = 0).
      const Eigen::Quaterniond qr(rot.transpose());
      robot->setupRevolute(j, mass, inertia, j - 1, btQuaternion(qr.x(), qr.y(), qr.z(), qr.w()),
                           btVector3(0, 0, 1), bt(pivot), bt(com[k]), true);
    }
    // Fingers: prismatic along ±y of the tool, q = half the opening (0 closed .. 25 mm).
    const Eigen::Vector3d tcp(0.0, 0.0, dh.d_m[5] + kTcpOffsetM);
    for (int f = 0; f < kFingerLinks; ++f) {
      const double side = f == 0 ? 1.0 : -1.0;
      const Eigen::Vector3d centre =
          tcp + Eigen::Vector3d(0.0, side * kFingerThicknessM * 0.5, -kFingerLengthM * 0.5);
      const double w = kFingerWidthM;
      const double t = kFingerThicknessM;
      const double l = kFingerLengthM;
      const btVector3 inertia(kFingerMassKg * (t * t + l * l) / 12.0,
                              kFingerMassKg * (w * w + l * l) / 12.0,
                              kFingerMassKg * (w * w + t * t) / 12.0);
      robot->setupPrismatic(kArmLinks + f, kFingerMassKg, inertia, kArmLinks - 1,
                            btQuaternion(0, 0, 0, 1), btVector3(0, side, 0),
                            bt(Eigen::Vector3d(centre - com[5])), btVector3(0, 0, 0), true);
    }
    robot->finalizeMultiDof();
    for (int j = 0; j < kArmLinks; ++j) {
      robot->setJointPos(j, scenario.robot.arm_q_rad[static_cast<std::size_t>(j)]);
    }
    const double half_open = std::clamp(scenario.robot.gripper_opening_m, 0.0, 0.05) * 0.5;
    robot->setJointPos(kArmLinks, half_open);
    robot->setJointPos(kArmLinks + 1, half_open);
    place_robot_base();
    world->addMultiBody(robot.get(), kRobot, kEnv | kObject);

    // Colliders, in link order: the Ridgeback's box on the base, capsules on the arm's links,
    // the gripper's body on link 6, boxes for the fingers.
    const RobotSpec& r = scenario.robot;
    auto* base_shape = new btCompoundShape();
    keep(std::unique_ptr<btCollisionShape>(base_shape));
    base_shape->addChildShape(
        btTransform(btQuaternion(0, 0, 0, 1),
                    btVector3(-r.mount_x_m, -r.mount_y_m, 0.22 - r.mount_z_m)),
        keep(std::make_unique<btBoxShape>(btVector3(0.48, 0.395, 0.21))));
    // Not against the environment: the base is moved kinematically (a fixed-base multibody) and
    // the environment is static, so their contacts can do nothing, yet the box 1 cm over the floor
    // kept a manifold whose contact and friction rows the solver iterated every step.
    add_collider(-1, base_shape, kRobot, kObject, 0.5);
    for (int j = 0; j < kArmLinks; ++j) {
      const auto k = static_cast<std::size_t>(j);
      auto* compound = new btCompoundShape();
      keep(std::unique_ptr<btCollisionShape>(compound));
      add_capsule(compound, Eigen::Vector3d::Zero(), Eigen::Vector3d(dh.a_m[k], 0.0, dh.d_m[k]),
                  kLinkRadiusM[k], com[k]);
      if (j == 5) {
        compound->addChildShape(
            btTransform(
                btQuaternion(0, 0, 0, 1),
                bt(Eigen::Vector3d(Eigen::Vector3d(0.0, 0.0, dh.d_m[5] + 0.0525) - com[5]))),
            keep(std::make_unique<btBoxShape>(btVector3(0.035, 0.045, 0.0525))));
      }
      add_collider(j, compound, kRobot, kEnv | kObject, 0.5);
    }
    for (int f = 0; f < kFingerLinks; ++f) {
      finger_colliders[static_cast<std::size_t>(f)] =
          add_collider(kArmLinks + f,
                       keep(std::make_unique<btBoxShape>(btVector3(
                           kFingerWidthM * 0.5, kFingerThicknessM * 0.5, kFingerLengthM * 0.5))),
                       kFinger, kEnv | kObject, kFingerFriction);
    }
    robot->updateCollisionObjectWorldTransforms(scratch_q, scratch_v);

    // Motors and limits (fixed order: arm joints, then fingers).
    for (int j = 0; j < kArmLinks; ++j) {
      auto m = std::make_unique<btMultiBodyJointMotor>(robot.get(), j, 0.0, 0.0);
      arm_motors[static_cast<std::size_t>(j)] = m.get();
      world->addMultiBodyConstraint(m.get());
      constraints.push_back(std::move(m));
    }
    for (int f = 0; f < kFingerLinks; ++f) {
      auto m = std::make_unique<btMultiBodyJointMotor>(robot.get(), kArmLinks + f, 0.0, 0.0);
      finger_motors[static_cast<std::size_t>(f)] = m.get();
      world->addMultiBodyConstraint(m.get());
      constraints.push_back(std::move(m));
      auto lim =
          std::make_unique<btMultiBodyJointLimitConstraint>(robot.get(), kArmLinks + f, 0.0, 0.025);
      world->addMultiBodyConstraint(lim.get());
      constraints.push_back(std::move(lim));
    }
    // The Hand-E's fingers are coupled (one rack and pinion): equal travel.
    auto gear = std::make_unique<btMultiBodyGearConstraint>(
        robot.get(), kArmLinks, robot.get(), kArmLinks + 1, btVector3(0, 0, 0), btVector3(0, 0, 0),
        btMatrix3x3::getIdentity(), btMatrix3x3::getIdentity());
    gear->setGearRatio(kGearRatio);
    // Couple positions, not only velocities: without a position term the two fingers drift apart
    // (one held at its open limit, the other sinking closed while the wrist turns), and the
    // "open" hand reaches the book with one finger across its edge.
    gear->setErp(0.2);
    gear->setMaxAppliedImpulse(1e3);
    world->addMultiBodyConstraint(gear.get());
    constraints.push_back(std::move(gear));
  }

  // For the free-motion rule: Σ m_k r_k over what joint j carries, each link no farther from j's
  // axis than the chain's lengths out to it, stretched (|a| + |d| per link), the Hand-E and the
  // fingers out to the fingertips.
  void torque_bounds() {
    const core::robot::DhParams& dh = geometry.arm().dh;
    for (int j = 0; j < kArmLinks; ++j) {
      double out = 0.0;
      double moment = 0.0;
      for (int k = j; k < kArmLinks; ++k) {
        const auto kk = static_cast<std::size_t>(k);
        out += std::abs(dh.a_m[kk]) + std::abs(dh.d_m[kk]);
        moment += robot->getLinkMass(k) * (out + (k == kArmLinks - 1 ? kTcpOffsetM : 0.0));
      }
      moment += kFingerLinks * kFingerMassKg * (out + kTcpOffsetM);
      mass_moment_bound[static_cast<std::size_t>(j)] = moment;
      if (j == 0) reach_bound_m = out + kTcpOffsetM;
    }
    for (int k = 0; k < kArmLinks + kFingerLinks; ++k) {
      const btVector3 i = robot->getLinkInertia(k);
      link_mass[static_cast<std::size_t>(k)] = robot->getLinkMass(k);
      link_inertia_trace[static_cast<std::size_t>(k)] = i.x() + i.y() + i.z();
    }
  }

  // The free-motion rule's second half: this sub-step's commanded velocity change is one the
  // motors reach within their torques, so the solved step would not be torque-limited. In the
  // present posture, per joint j (axis a_j through o_j; links k it carries, of mass m_k at c_k):
  // M_jj <= Σ m_k |a_j × (c_k − o_j)|² + tr(I_k) (the mass matrix's diagonal, rotational part
  // bounded by the trace), |M_ji| <= sqrt(M_jj M_ii), gravity exactly |a_j · Σ m_k (c_k − o_j) ×
  // g|, and the velocity-product torques <= Σ m_k r_k · R · Ω² (Ω = Σ|q̇|). A harder change (a
  // protective stop, a jump of the servo's target) is left to Bullet's motors.
  bool motors_reach_targets(double dt) {
    std::array<btVector3, kArmLinks + kFingerLinks> c{};
    for (int k = 0; k < kArmLinks + kFingerLinks; ++k) {
      c[static_cast<std::size_t>(k)] =
          robot->getLink(k).m_collider->getWorldTransform().getOrigin();
    }
    const btVector3 g = world->getGravity();
    std::array<double, 6> m_diag{};
    std::array<double, 6> gravity{};
    double omega = 0.0;
    for (int j = 0; j < kArmLinks; ++j) {
      const auto jj = static_cast<std::size_t>(j);
      const btTransform& t = robot->getLink(j).m_collider->getWorldTransform();
      const btVector3 axis = t.getBasis().getColumn(2);
      const btVector3 origin = t.getOrigin() - t.getBasis() * bt(com[jj]);
      double inertia = 0.0;
      btVector3 moment(0, 0, 0);
      for (int k = j; k < kArmLinks + kFingerLinks; ++k) {
        const auto kk = static_cast<std::size_t>(k);
        const btVector3 r = c[kk] - origin;
        inertia += link_mass[kk] * axis.cross(r).length2() + link_inertia_trace[kk];
        moment += link_mass[kk] * r;
      }
      m_diag[jj] = inertia;
      gravity[jj] = std::abs(axis.dot(moment.cross(g)));
      omega += std::abs(robot->getJointVel(j));
    }
    std::array<double, 6> accel{};
    for (std::size_t i = 0; i < 6; ++i) {
      accel[i] = std::abs(qd_cmd[i] - robot->getJointVel(static_cast<int>(i))) / dt;
    }
    for (std::size_t j = 0; j < 6; ++j) {
      double torque = gravity[j] + mass_moment_bound[j] * reach_bound_m * omega * omega;
      for (std::size_t i = 0; i < 6; ++i) torque += std::sqrt(m_diag[j] * m_diag[i]) * accel[i];
      if (torque > kJointTorqueNm[j]) return false;
    }
    return true;
  }

  void build(std::int64_t) {
    world = std::make_unique<btMultiBodyDynamicsWorld>(&dispatcher, &broadphase, &solver,
                                                       &collision_config);
    world->setGravity(btVector3(0, 0, -scenario.physics.gravity_mps2));
    btContactSolverInfo& info = world->getSolverInfo();
    info.m_numIterations = scenario.physics.solver_iterations;
    info.m_solverMode |= SOLVER_USE_2_FRICTION_DIRECTIONS;
    // Up to 50 iterations (grasps need them); stop early once the rows have converged (a
    // deterministic test on the residual, so runs stay bit-identical).
    info.m_leastSquaresResidualThreshold = 0.0;

    // 1. the floor; 2. the table (top, legs); 3. the instruments; 4. the book; 5. the robot.
    // The floor is a large slab, not a btStaticPlaneShape: a plane's bounding box is infinite, so
    // the broadphase paired it with every arm link, the fingers and the book, and the narrowphase
    // ran those pairs (none ever touching) every step. A slab's box ends at z = 0 (+ margin),
    // below everything that is not on the floor.
    btCollisionShape* floor = keep(std::make_unique<btBoxShape>(
        btVector3(kFloorHalfSizeM, kFloorHalfSizeM, kFloorHalfThicknessM)));
    motion_states.push_back(std::make_unique<btDefaultMotionState>(
        btTransform(btQuaternion(0, 0, 0, 1), btVector3(0, 0, -kFloorHalfThicknessM))));
    btRigidBody::btRigidBodyConstructionInfo floor_info(0.0, motion_states.back().get(), floor);
    floor_info.m_friction = kTableFriction;
    statics.push_back(std::make_unique<btRigidBody>(floor_info));
    world->addRigidBody(statics.back().get(), kEnv, kRobot | kObject | kFinger);
    const TableSpec& t = scenario.table;
    add_static_box({t.x_m, t.y_m, t.height_m - t.top_thickness_m * 0.5},
                   {t.size_x_m, t.size_y_m, t.top_thickness_m}, 0.0);
    const double leg_h = t.height_m - t.top_thickness_m;
    for (double sx : {-1.0, 1.0}) {
      for (double sy : {-1.0, 1.0}) {
        add_static_box({t.x_m + sx * (t.size_x_m * 0.5 - 0.05),
                        t.y_m + sy * (t.size_y_m * 0.5 - 0.05), leg_h * 0.5},
                       {0.05, 0.05, leg_h}, 0.0);
      }
    }
    for (const BoxSpec& b : scenario.instruments) {
      add_static_box({b.x_m, b.y_m, b.z_m}, {b.size_x_m, b.size_y_m, b.size_z_m}, b.yaw_rad);
    }

    const ObjectSpec& o = scenario.object;
    btCollisionShape* book_shape = keep(std::make_unique<btBoxShape>(
        btVector3(o.width_m * 0.5, o.height_m * 0.5, o.thickness_m * 0.5)));
    const Eigen::Isometry3d cover = geometry.scripted_object_pose(0.0);
    rest_cover_z = cover.translation().z();
    motion_states.push_back(std::make_unique<btDefaultMotionState>(bt(cover_to_box(cover))));
    btRigidBody::btRigidBodyConstructionInfo book_info(0.0, motion_states.back().get(), book_shape);
    book_info.m_friction = o.friction;
    book = std::make_unique<btRigidBody>(book_info);
    book->setCollisionFlags(book->getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
    book->setActivationState(DISABLE_DEACTIVATION);
    world->addRigidBody(book.get(), kObject, kEnv | kRobot | kFinger);

    build_robot();
    torque_bounds();
    q = scenario.robot.arm_q_rad;
    opening_m = scenario.robot.gripper_opening_m;
  }

  Eigen::Isometry3d cover_to_box(const Eigen::Isometry3d& cover) const {
    return cover * Eigen::Translation3d(0.0, 0.0, -scenario.object.thickness_m * 0.5);
  }
  Eigen::Isometry3d world_T_object() const {
    return eig(book->getWorldTransform()) *
           Eigen::Translation3d(0.0, 0.0, scenario.object.thickness_m * 0.5);
  }

  Eigen::Isometry3d world_T_flange() const {
    const btMultiBodyLinkCollider* c = robot->getLink(kArmLinks - 1).m_collider;
    const Eigen::Isometry3d com_frame = eig(c->getWorldTransform());
    return com_frame * Eigen::Translation3d(-com[5]) *
           Eigen::Translation3d(0.0, 0.0, geometry.arm().dh.d_m[5]);
  }

  void make_book_dynamic() {
    const ObjectSpec& o = scenario.object;
    world->removeRigidBody(book.get());
    book->setCollisionFlags(book->getCollisionFlags() & ~btCollisionObject::CF_KINEMATIC_OBJECT);
    btVector3 inertia;
    book->getCollisionShape()->calculateLocalInertia(o.mass_kg, inertia);
    book->setMassProps(o.mass_kg, inertia);
    book->updateInertiaTensor();
    book->setLinearVelocity(btVector3(0, 0, 0));
    book->setAngularVelocity(btVector3(0, 0, 0));
    book->setGravity(world->getGravity());
    world->addRigidBody(book.get(), kObject, kEnv | kRobot | kFinger);
  }

  // After each step: does a robot link (arm, Hand-E, fingers; not the base box, moved
  // kinematically and colliding with the book only) have a contact point (Bullet adds one within
  // its contact-breaking distance, i.e. shortly before a touch), and is the book in play (touched
  // by the robot, or free and not yet at rest)? Both are functions of the state: runs stay
  // bit-identical.
  void classify_contacts() {
    const btCollisionObject* base = robot->getBaseCollider();
    robot_in_contact = false;
    bool robot_on_book = false;
    const int n = world->getDispatcher()->getNumManifolds();
    for (int i = 0; i < n; ++i) {
      const btPersistentManifold* m = world->getDispatcher()->getManifoldByIndexInternal(i);
      if (m->getNumContacts() == 0) continue;
      const btCollisionObject* a = m->getBody0();
      const btCollisionObject* b = m->getBody1();
      const bool robot_a = btMultiBodyLinkCollider::upcast(a) != nullptr;
      const bool robot_b = btMultiBodyLinkCollider::upcast(b) != nullptr;
      const bool with_book = a == book.get() || b == book.get();
      if ((robot_a && a != base) || (robot_b && b != base)) robot_in_contact = true;
      if ((robot_a || robot_b) && with_book && !scripted) robot_on_book = true;
    }
    if (scripted) {
      book_in_play = false;
      book_rest_steps = 0;
      return;
    }
    const bool slow = book->getLinearVelocity().length() < kBookRestSpeedMps &&
                      book->getAngularVelocity().length() < kBookRestSpinRadps;
    book_rest_steps = (slow && !robot_on_book) ? std::min(book_rest_steps + 1, kBookRestSteps) : 0;
    book_in_play = robot_on_book || book_rest_steps < kBookRestSteps;
  }

  bool touches(const btCollisionObject* finger) const {
    const int n = world->getDispatcher()->getNumManifolds();
    for (int i = 0; i < n; ++i) {
      const btPersistentManifold* m = world->getDispatcher()->getManifoldByIndexInternal(i);
      const bool pair = (m->getBody0() == finger && m->getBody1() == book.get()) ||
                        (m->getBody1() == finger && m->getBody0() == book.get());
      if (!pair) continue;
      for (int k = 0; k < m->getNumContacts(); ++k) {
        if (m->getContactPoint(k).getDistance() < kContactToleranceM) return true;
      }
    }
    return false;
  }

  // The tool (the Hand-E's body on the last arm link, its fingers) touches something that is not
  // the robot: a contact point within the tolerance in Bullet's manifolds, as the fingers' own
  // test. The UR emulator's tool-contact detection reads it.
  bool tool_touches_anything() const {
    const std::array<const btCollisionObject*, 3> tool{robot->getLink(kArmLinks - 1).m_collider,
                                                       finger_colliders[0], finger_colliders[1]};
    const auto is_tool = [&](const btCollisionObject* o) {
      return std::find(tool.begin(), tool.end(), o) != tool.end();
    };
    const int n = world->getDispatcher()->getNumManifolds();
    for (int i = 0; i < n; ++i) {
      const btPersistentManifold* m = world->getDispatcher()->getManifoldByIndexInternal(i);
      const btCollisionObject* a = m->getBody0();
      const btCollisionObject* b = m->getBody1();
      if (!is_tool(a) && !is_tool(b)) continue;
      const btCollisionObject* other = is_tool(a) ? b : a;
      if (btMultiBodyLinkCollider::upcast(other) != nullptr) continue;  // the robot itself
      for (int k = 0; k < m->getNumContacts(); ++k) {
        if (m->getContactPoint(k).getDistance() < kContactToleranceM) return true;
      }
    }
    return false;
  }

  void advance(std::int64_t t_ns, double dt, const Actuation& a) {
    // Base: the wheels' body twist, under the base's acceleration limits.
    const core::robot::BaseTwist want = kinematics.twist(a.wheel_radps);
    auto approach = [dt](double v, double target, double accel) {
      return v + std::clamp(target - v, -accel * dt, accel * dt);
    };
    base_twist.vx_mps = approach(base_twist.vx_mps, want.vx_mps, kBaseAccelMps2);
    base_twist.vy_mps = approach(base_twist.vy_mps, want.vy_mps, kBaseAccelMps2);
    base_twist.omega_radps =
        approach(base_twist.omega_radps, want.omega_radps, kBaseAngAccelRadps2);
    const double yaw_mid = base_pose.yaw_rad + 0.5 * base_twist.omega_radps * dt;
    base_pose.x_m +=
        (base_twist.vx_mps * std::cos(yaw_mid) - base_twist.vy_mps * std::sin(yaw_mid)) * dt;
    base_pose.y_m +=
        (base_twist.vx_mps * std::sin(yaw_mid) + base_twist.vy_mps * std::cos(yaw_mid)) * dt;
    base_pose.yaw_rad += base_twist.omega_radps * dt;
    place_robot_base();

    // Arm motors track the controller's commanded velocity, within the joints' torques.
    for (std::size_t j = 0; j < 6; ++j) {
      arm_motors[j]->setVelocityTarget(qd_cmd[j]);
      arm_motors[j]->setMaxAppliedImpulse(kJointTorqueNm[j] * dt);
    }
    // Fingers: follow the Hand-E's own opening; once it reports the object, push towards the
    // commanded target with the commanded force (the squeeze that holds the book).
    for (std::size_t f = 0; f < 2; ++f) {
      const double qf = robot->getJointPos(kArmLinks + static_cast<int>(f));
      const double goal =
          (a.fingers_stopped_on_object ? a.finger_target_m : a.finger_opening_m) * 0.5;
      const double v = std::clamp((goal - qf) / 0.01, -a.finger_speed_mps * 0.5 - 0.01,
                                  a.finger_speed_mps * 0.5 + 0.01);
      finger_motors[f]->setVelocityTarget(v);
      finger_qd_target[f] = v;
      finger_motors[f]->setMaxAppliedImpulse(std::max(a.grip_force_n, 20.0) * dt);
    }
    if (scripted) {
      const Eigen::Isometry3d cover =
          geometry.scripted_object_pose(static_cast<double>(t_ns) * 1e-9);
      book->getMotionState()->setWorldTransform(bt(cover_to_box(cover)));
      rest_cover_z = cover.translation().z();
    }
    if (robot_in_contact || book_in_play || !options.kinematic_free_motion ||
        !motors_reach_targets(dt)) {
      dynamic_step(dt);
    } else {
      kinematic_step(dt);
    }
    classify_contacts();

    for (int j = 0; j < kArmLinks; ++j) {
      q[static_cast<std::size_t>(j)] = robot->getJointPos(j);
      qd[static_cast<std::size_t>(j)] = robot->getJointVel(j);
    }
    opening_m = robot->getJointPos(kArmLinks) + robot->getJointPos(kArmLinks + 1);
    update_contact(a);
    held = touches(finger_colliders[0]) && touches(finger_colliders[1]);
  }

  // A full Bullet step: the motors, limits and gear, and every contact, solved. Iterations: the
  // scenario's (50) while the book is in play (a grasp needs them), fewer while the robot touches
  // only static geometry (the table, an instrument).
  void dynamic_step(double dt) {
    world->getSolverInfo().m_numIterations =
        book_in_play ? scenario.physics.solver_iterations
                     : std::min(kFreeSolverIterations, scenario.physics.solver_iterations);
    world->stepSimulation(dt, 0, dt);
    if (!scripted) {
      book->getMotionState()->getWorldTransform(book->getWorldTransform());
    }
    ++dynamic_steps;
  }

  // Free motion: no robot link within Bullet's contact-breaking distance of anything and the book
  // on its script or at rest. Then the solved step's answer is known without solving it: the
  // velocity motors reach their targets (the joints' torques are far from their limits in free
  // motion: BulletArm.KinematicFreeMotionMatchesTheMotors checks the two paths side by side), the
  // fingers reach theirs within their stroke, and nothing else moves. So the joints are integrated
  // as Bullet's own semi-implicit step would (q += dt * qd_new), the colliders re-posed, and only
  // the collision detection runs, which finds the next contact one step after it appears, within
  // the breaking distance (a few mm for the links; they move < 1 mm per step).
  void kinematic_step(double dt) {
    for (int j = 0; j < kArmLinks; ++j) {
      const double v = qd_cmd[static_cast<std::size_t>(j)];
      robot->setJointVel(j, v);
      robot->setJointPos(j, robot->getJointPos(j) + dt * v);
    }
    for (int f = 0; f < kFingerLinks; ++f) {
      const int link = kArmLinks + f;
      const double v = finger_qd_target[static_cast<std::size_t>(f)];
      const double next = std::clamp(robot->getJointPos(link) + dt * v, 0.0, kFingerStrokeM);
      robot->setJointVel(link, (next - robot->getJointPos(link)) / dt);
      robot->setJointPos(link, next);
    }
    robot->updateCollisionObjectWorldTransforms(scratch_q, scratch_v);
    if (scripted) {
      book->saveKinematicState(dt);  // what stepSimulation does for a kinematic body
    } else {
      book->setLinearVelocity(btVector3(0, 0, 0));  // at rest: it stays where it lies
      book->setAngularVelocity(btVector3(0, 0, 0));
    }
    world->performDiscreteCollisionDetection();
    ++kinematic_steps;
  }

  void update_contact(const Actuation& a) {
    const Eigen::Isometry3d world_T_tcp = world_T_flange() * geometry.flange_T_tcp();
    double s0 = 0.0;
    double s1 = 0.0;
    double chord = 0.0;
    if (geometry.closing_chord(world_T_tcp.inverse() * world_T_object(), s0, s1)) {
      // Between the fingers as they are (finger 0 on +y, finger 1 on -y), or as the Hand-E
      // would have them.
      const double plus = std::max(a.finger_opening_m * 0.5, robot->getJointPos(kArmLinks));
      const double minus = std::max(a.finger_opening_m * 0.5, robot->getJointPos(kArmLinks + 1));
      if (s0 >= -minus - kContactToleranceM && s1 <= plus + kContactToleranceM &&
          s1 - s0 > kContactToleranceM) {
        chord = s1 - s0;
      }
    }
    // While the fingers hold it, small wobbles of the squeezed book must not read as "taken
    // away" (the Hand-E would close on): keep the opening it stopped at.
    if (a.fingers_stopped_on_object && latched_contact_m > 0.0 &&
        std::abs(chord - latched_contact_m) < kHeldHysteresisM) {
      contact_m = latched_contact_m;
    } else {
      contact_m = chord;
      latched_contact_m = a.fingers_stopped_on_object ? chord : 0.0;
      if (!a.fingers_stopped_on_object) latched_contact_m = chord;
    }
    if (scripted && chord > 0.0 && a.finger_opening_m <= chord + kContactToleranceM) {
      scripted = false;  // touched: from now on the book is a dynamic body
      rest_cover_z = world_T_object().translation().z();
      make_book_dynamic();
    }
  }
};

BulletPhysics::BulletPhysics(const Scenario& scenario, const CellGeometry& geometry,
                             const can_wheels::BaseConfig& base, BulletOptions options)
    : impl_(std::make_unique<Impl>(scenario, geometry, base)) {
  impl_->options = options;
  impl_->base_pose = {scenario.robot.base_x_m, scenario.robot.base_y_m,
                      scenario.robot.base_yaw_rad};
  impl_->build(0);
}

BulletPhysics::~BulletPhysics() {
  // Constraints and bodies leave the world before it goes.
  Impl& m = *impl_;
  for (auto& c : m.constraints) m.world->removeMultiBodyConstraint(c.get());
  for (auto& c : m.colliders) m.world->removeCollisionObject(c.get());
  m.world->removeMultiBody(m.robot.get());
  m.world->removeRigidBody(m.book.get());
  for (auto& b : m.statics) m.world->removeRigidBody(b.get());
  m.constraints.clear();
  m.robot.reset();
  m.world.reset();
}

void BulletPhysics::step(const Joints& qd_cmd, double, Joints& q, Joints& qd) {
  impl_->qd_cmd = qd_cmd;
  q = impl_->q;
  qd = impl_->qd;
}

double BulletPhysics::closing_contact_m(std::int64_t) const {
  return impl_->contact_m;
}
double BulletPhysics::opening_contact_m(std::int64_t) const {
  return 0.0;
}

void BulletPhysics::advance(std::int64_t t_ns, double dt_s, const Actuation& a) {
  impl_->advance(t_ns, dt_s, a);
}

BodyTruth BulletPhysics::truth() const {
  const Impl& m = *impl_;
  BodyTruth t;
  t.base_x_m = m.base_pose.x_m;
  t.base_y_m = m.base_pose.y_m;
  t.base_yaw_rad = m.base_pose.yaw_rad;
  t.arm_q_rad = m.q;
  t.world_T_object = m.world_T_object();
  t.object_lift_m = t.world_T_object.translation().z() - m.rest_cover_z;
  t.object_between_fingers = m.held;
  t.finger_opening_m = m.opening_m;
  return t;
}

const Joints& BulletPhysics::arm_q() const {
  return impl_->q;
}

Eigen::Isometry3d BulletPhysics::world_T_base() const {
  return CellGeometry::world_T_base(impl_->base_pose);
}

Eigen::Isometry3d BulletPhysics::bullet_world_T_flange() const {
  return impl_->world_T_flange();
}

double BulletPhysics::finger_position_m(int finger) const {
  return impl_->robot->getJointPos(kArmLinks + finger);
}

bool BulletPhysics::tool_in_contact() const {
  return impl_->tool_touches_anything();
}

bool BulletPhysics::finger_touches_object(int finger) const {
  return impl_->touches(impl_->finger_colliders[static_cast<std::size_t>(finger)]);
}

std::uint64_t BulletPhysics::kinematic_steps() const {
  return impl_->kinematic_steps;
}

std::uint64_t BulletPhysics::dynamic_steps() const {
  return impl_->dynamic_steps;
}

std::uint64_t BulletPhysics::state_hash() const {
  const Impl& m = *impl_;
  StateHasher h;
  h.add(m.base_pose.x_m);
  h.add(m.base_pose.y_m);
  h.add(m.base_pose.yaw_rad);
  for (int j = 0; j < kArmLinks + kFingerLinks; ++j) {
    h.add(static_cast<double>(m.robot->getJointPos(j)));
    h.add(static_cast<double>(m.robot->getJointVel(j)));
  }
  const btTransform& b = m.book->getWorldTransform();
  for (int i = 0; i < 3; ++i) {
    h.add(static_cast<double>(b.getOrigin()[i]));
    for (int j = 0; j < 3; ++j) h.add(static_cast<double>(b.getBasis()[i][j]));
    h.add(static_cast<double>(m.book->getLinearVelocity()[i]));
    h.add(static_cast<double>(m.book->getAngularVelocity()[i]));
  }
  h.add(m.scripted);
  h.add(m.held);
  return h.value();
}

}  // namespace labmm::drivers::sim::world
