#pragma once
// A lab cell composed from main's real simulated devices, for the mission's tests before (and
// beside) SimCell: the UR emulator (ideal joint plant) over MemoryLink, SimPumaBus on a
// socketpair CAN bus, the simulated Hand-E behind its RTU slave and SimRegisterPort, and the
// SyntheticCamera rendering the book from the camera pose given by FK of the emulator's joints.
// Kinematic stand-in physics: the base integrates the drives' wheel speeds, the book follows a
// scripted straight slide, then lies still; the fingers stop at its thickness when the TCP is
// at the book; a held book moves with the TCP. Everything is stepped from the VirtualClock hook
// in 1 ms sub-steps, in a fixed order.
#include <cmath>
#include <cstdint>
#include <memory>

#include "labmm/core/robot/dh_model.hpp"
#include "labmm/core/robot/forward_kinematics.hpp"
#include "labmm/core/robot/frames.hpp"
#include "labmm/core/robot/mecanum_kinematics.hpp"
#include "labmm/core/runtime/virtual_clock.hpp"
#include "labmm/core/vision/benchmark_assets.hpp"
#include "labmm/core/vision/synthetic_camera.hpp"
#include "labmm/drivers/can_wheels/base_config.hpp"
#include "labmm/drivers/linux/socketpair_can_port.hpp"
#include "labmm/drivers/sim/hande/hande_rtu_slave.hpp"
#include "labmm/drivers/sim/hande/sim_register_port.hpp"
#include "labmm/drivers/sim/hande/simulated_hande.hpp"
#include "labmm/drivers/sim/puma/sim_puma_bus.hpp"
#include "labmm/drivers/sim/ur_emulator/memory_link.hpp"
#include "labmm/drivers/sim/ur_emulator/ur_emulator.hpp"
#include "wiring/mission_system.hpp"

namespace labmm::test {

struct TestCellScript {
  double book_x_m = 0.95;  // world (floor) frame; the base starts at the origin
  double book_y_m = 0.05;
  double book_yaw_rad = 0.1;
  double slide_vx_mps = 0.0;  // scripted slide, from slide_start_s for slide_s
  double slide_vy_mps = -0.04;
  double slide_start_s = 0.0;
  double slide_s = 2.5;
  double thickness_m = 0.03;
  std::uint64_t noise_seed = 1;
};

class TestCell final : public drivers::sim::FingerContact {
 public:
  static constexpr double kTableZ = 0.75;  // table top above the floor
  static constexpr double kMountZ = 0.45;  // the arm's DH base above the floor

  explicit TestCell(const TestCellScript& script = {}) : script_(script) {
    namespace robot = core::robot;
    base_T_arm_ = robot::Pose(Eigen::Translation3d(0.0, 0.0, kMountZ));
    flange_T_camera_ = robot::ArmFrames{}.T_flange_camera;
    flange_T_tcp_ = robot::ArmFrames{}.T_flange_tcp;
    model_ = robot::ur5e_model();

    drivers::sim::UrEmulatorConfig ec;
    ec.start_running = true;
    emulator_ = std::make_unique<drivers::sim::UrEmulator>(ec, link_.emulator_streams());
    emulator_->model().set_q({0.0, -1.571, 1.571, -1.571, -1.571, 0.0});

    drivers::linux::SocketpairCanPort::connect(host_can_, drive_can_);
    bus_ = std::make_unique<drivers::sim::puma::SimPumaBus>(drive_can_, base_config_);

    drivers::sim::SimulatedHandeConfig hc;
    hc.activation_duration_ns = 300'000'000;
    hande_ = std::make_unique<drivers::sim::SimulatedHande>(hc);
    hande_->set_contact(this);
    slave_ = std::make_unique<drivers::sim::HandeRtuSlave>(*hande_, 9);
    port_ = std::make_unique<drivers::sim::SimRegisterPort>(*slave_);

    const auto assets = core::vision::load_benchmark_assets();
    texture_ = assets.objects.at(0).texture;
    width_m_ = assets.objects.at(0).width_m;
    height_m_ = assets.objects.at(0).height_m;
    core::vision::RenderScene scene;
    scene.camera = intrinsics_;
    scene.background_normal = {0.0, 0.0, 1.0};
    scene.background_d = kTableZ;
    scene.supersample = 1;
    scene.noise_seed = script.noise_seed;
    scene.photometric.read_noise_dn = 1.0;
    core::vision::TexturedPlane book;
    book.texture = texture_;
    book.width_m = width_m_;
    book.height_m = height_m_;
    book.id = 1;
    scene.planes.push_back(book);
    camera_ = std::make_unique<core::vision::SyntheticCamera>(scene);
    book_T_ = rest_pose();

    clock_.set_step_hook([this](std::int64_t from, std::int64_t to) { advance(from, to); });
  }

  core::runtime::VirtualClock& clock() { return clock_; }

  firmware::MissionBackends backends() {
    drivers::ur::UrDriverConfig uc;
    uc.script.reverse_port = drivers::sim::MemoryLink::kReversePort;
    uc.script.trajectory_port = drivers::sim::MemoryLink::kTrajectoryPort;
    uc.script.script_command_port = drivers::sim::MemoryLink::kScriptCommandPort;
    return firmware::MissionBackends{
        host_can_,
        base_config_,
        drivers::ur::UrDriverStreams{link_.rtde.client(), link_.primary.client(),
                                     link_.dashboard.client(), link_.reverse.server(),
                                     link_.trajectory.server(), link_.script_command.server(),
                                     &link_.script_sender.server()},
        uc,
        *port_,
        *camera_,
        intrinsics_,
        texture_,
        width_m_,
        height_m_,
        flange_T_camera_,
        base_T_arm_};
  }

  // Ground truth (scoring only).
  core::robot::Pose world_T_book() const { return book_T_; }
  core::robot::Pose world_T_camera() const { return world_T_flange() * flange_T_camera_; }
  double lift_m() const { return book_T_.translation().z() - rest_z(); }
  bool held() const { return held_; }
  double base_x_m() const { return base_.x_m; }
  drivers::sim::UrEmulator& emulator() { return *emulator_; }

  double closing_contact_m(std::int64_t) const override {
    return tcp_at_book() || held_ ? script_.thickness_m : 0.0;
  }
  double opening_contact_m(std::int64_t) const override { return 0.0; }

 private:
  double rest_z() const { return kTableZ + script_.thickness_m; }
  core::robot::Pose rest_pose() const {
    core::robot::Pose T = core::robot::Pose::Identity();
    T.linear() =
        Eigen::AngleAxisd(script_.book_yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    T.translation() = Eigen::Vector3d(script_.book_x_m, script_.book_y_m, rest_z());
    return T;
  }
  core::robot::Pose world_T_flange() const {
    return core::robot::T_world_base(base_) * base_T_arm_ *
           core::robot::fk_flange(model_, joints());
  }
  core::robot::Joints joints() const {
    core::robot::Joints q;
    for (int i = 0; i < 6; ++i) q[i] = emulator_->model().q()[static_cast<std::size_t>(i)];
    return q;
  }
  bool tcp_at_book() const {
    const Eigen::Vector3d tcp = (world_T_flange() * flange_T_tcp_).translation();
    const Eigen::Vector3d d = tcp - book_T_.translation();
    return std::hypot(d.x(), d.y()) < 0.03 && std::abs(d.z()) < 0.03;
  }

  void advance(std::int64_t from_ns, std::int64_t to_ns) {
    constexpr std::int64_t kStepNs = 1'000'000;
    for (std::int64_t t = from_ns + kStepNs; t <= to_ns + kStepNs - 1; t += kStepNs) {
      const std::int64_t now = std::min(t, to_ns);
      const double dt = static_cast<double>(now - now_ns_) * 1e-9;
      now_ns_ = now;
      emulator_->step(now);
      bus_->step(now);
      hande_->step(now);
      // Base: the least-squares twist of the drives' wheel speeds, integrated in the world.
      const core::robot::BaseTwist tw = kinematics_.twist(bus_->wheel_speeds_radps());
      const double c = std::cos(base_.yaw_rad), s = std::sin(base_.yaw_rad);
      base_.x_m += (c * tw.vx_mps - s * tw.vy_mps) * dt;
      base_.y_m += (s * tw.vx_mps + c * tw.vy_mps) * dt;
      base_.yaw_rad += tw.omega_radps * dt;
      // Book: held (moves with the TCP), scripted slide, or still.
      const bool holding = hande_->status().obj == 2 && (tcp_at_book() || held_);
      if (holding && !held_) {
        held_ = true;
        tcp_T_book_ = (world_T_flange() * flange_T_tcp_).inverse() * book_T_;
      } else if (!holding) {
        held_ = false;
      }
      const double t_s = static_cast<double>(now) * 1e-9;
      if (held_) {
        book_T_ = world_T_flange() * flange_T_tcp_ * tcp_T_book_;
      } else if (t_s > script_.slide_start_s && t_s <= script_.slide_start_s + script_.slide_s) {
        book_T_.translation().x() += script_.slide_vx_mps * dt;
        book_T_.translation().y() += script_.slide_vy_mps * dt;
      }
      if (now >= next_frame_ns_) {
        render(now);
        next_frame_ns_ += kFramePeriodNs;
      }
    }
  }

  void render(std::int64_t now_ns) {
    core::vision::TexturedPlane& p = camera_->world().planes[0];
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) p.r(r, c) = book_T_.linear()(r, c);
    p.t_m = {book_T_.translation().x(), book_T_.translation().y(), book_T_.translation().z()};
    const core::robot::Pose cam = world_T_camera();
    cv::Matx33d r;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) r(i, j) = cam.linear()(i, j);
    camera_->capture(r, {cam.translation().x(), cam.translation().y(), cam.translation().z()},
                     now_ns);
  }

  static constexpr std::int64_t kFramePeriodNs = 33'333'333;
  TestCellScript script_;
  core::robot::ArmModel model_;
  core::robot::Pose base_T_arm_, flange_T_camera_, flange_T_tcp_;
  core::runtime::VirtualClock clock_;
  drivers::sim::MemoryLink link_;
  std::unique_ptr<drivers::sim::UrEmulator> emulator_;
  drivers::linux::SocketpairCanPort host_can_, drive_can_;
  drivers::can_wheels::BaseConfig base_config_;
  std::unique_ptr<drivers::sim::puma::SimPumaBus> bus_;
  core::robot::MecanumKinematics kinematics_{base_config_.geometry};
  std::unique_ptr<drivers::sim::SimulatedHande> hande_;
  std::unique_ptr<drivers::sim::HandeRtuSlave> slave_;
  std::unique_ptr<drivers::sim::SimRegisterPort> port_;
  core::vision::CameraIntrinsics intrinsics_;
  cv::Mat texture_;
  double width_m_ = 0.0, height_m_ = 0.0;
  std::unique_ptr<core::vision::SyntheticCamera> camera_;
  core::robot::BasePose2d base_;
  core::robot::Pose book_T_ = core::robot::Pose::Identity();
  core::robot::Pose tcp_T_book_ = core::robot::Pose::Identity();
  bool held_ = false;
  std::int64_t now_ns_ = 0;
  std::int64_t next_frame_ns_ = 0;
};

}  // namespace labmm::test
