#pragma once
// The robot's hal endpoints for `labmm run`, built from a checked RobotConfig: the UR driver's
// TCP streams (robot ports + the PC's reverse servers, all shifted by port_offset), the wheel
// drives' CAN port (SocketCAN, or the simulated Puma drives on a socketpair bus, stepped by a
// thread), the gripper's register port (libmodbus RTU on the serial device, or the simulated
// Hand-E behind a pseudo-terminal, so the real RTU code runs either way) and the camera (V4L2
// capture or a recorded sequence) behind a thread. `mission_backends()` hands them to the
// MissionSystem.
//
// bring_up() opens the devices one by one and waits, for at most robot.bring_up_timeout_s
// each, until each answers: the arm (RTDE, primary and dashboard accept the connection and the
// dashboard greets), the gripper (one status read over the RTU link), the camera (a first
// frame of the configured size). The base comes last, so no wheel is commanded, nor a drive
// enabled, until every other device the mission needs has answered. A device that does not
// answer throws DeviceError naming its key (exit 1); whatever was opened is closed again, and
// every thread started is joined, also while an exception unwinds.
#include <atomic>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>

#include <opencv2/core.hpp>

#include "config/robot_config.hpp"
#include "labmm/core/runtime/hal/can_port.hpp"
#include "labmm/core/runtime/hal/clock.hpp"
#include "labmm/core/runtime/hal/register_port.hpp"
#include "labmm/core/runtime/hal/rgbd_source.hpp"
#include "labmm/drivers/ur/ur_driver.hpp"
#include "wiring/mission_system.hpp"

namespace labmm::drivers::linux {
class TcpClientStream;
class TcpServerStream;
class SocketCanPort;
class SocketpairCanPort;
class PtyPair;
}  // namespace labmm::drivers::linux
namespace labmm::drivers::sim {
class HandeServerThread;
namespace puma {
class SimPumaBus;
}
}  // namespace labmm::drivers::sim
namespace labmm::drivers::gripper {
class ModbusRtuPort;
}

namespace labmm::firmware {

struct DeviceError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class RunBackends {
 public:
  RunBackends(const config::RobotConfig& config, const core::runtime::Clock& clock);
  ~RunBackends();
  // Opens every device and waits until each answers (see above). Throws DeviceError.
  void bring_up();
  RunBackends(const RunBackends&) = delete;
  RunBackends& operator=(const RunBackends&) = delete;

  MissionBackends mission_backends();

  // The simulated Hand-E's registers as the RTU bytes left them (simulated backend only): what
  // the gripper was actually commanded, seen from the device's side of the serial link.
  struct SimulatedGripperView {
    bool activate = false;
    bool go_to = false;
    int position = 0;  // rPR: 0 open .. 255 closed
    double opening_m = 0.0;
  };
  std::optional<SimulatedGripperView> simulated_gripper();

  // What the simulated drives received (simulated backend only; zeros before bring_up() reached
  // the base): the proof, seen from the drives' side of the bus, that nothing moved.
  struct SimulatedBaseView {
    bool started = false;
    std::uint64_t frames_in = 0;
    double max_abs_setpoint_rpm = 0.0;  // the largest wheel speed any drive was told
    bool any_enabled = false;           // a drive's output stage was enabled
  };
  std::optional<SimulatedBaseView> simulated_base() const;

 private:
  void open_arm(const config::RobotArmConfig& arm);
  void open_base(const config::RobotBaseConfig& base);
  void open_gripper(const config::RobotGripperConfig& gripper);
  void open_camera(const config::RobotCameraConfig& camera, const core::runtime::Clock& clock);

  void bring_up_arm(const config::RobotArmConfig& arm);

  const config::RobotConfig config_;
  const core::runtime::Clock& clock_;
  std::int64_t bring_up_timeout_ns_;
  drivers::ur::UrDriverConfig ur_config_;
  std::unique_ptr<drivers::linux::TcpClientStream> rtde_, primary_, dashboard_;
  std::unique_ptr<drivers::linux::TcpServerStream> reverse_, trajectory_, script_command_,
      script_sender_;
  drivers::can_wheels::BaseConfig base_config_;
  std::unique_ptr<drivers::linux::SocketCanPort> socketcan_;
  std::unique_ptr<drivers::linux::SocketpairCanPort> host_can_, drive_can_;
  std::unique_ptr<drivers::sim::puma::SimPumaBus> sim_bus_;
  std::unique_ptr<drivers::linux::PtyPair> pty_;
  std::unique_ptr<drivers::sim::HandeServerThread> sim_hande_;
  std::unique_ptr<drivers::gripper::ModbusRtuPort> gripper_;
  std::unique_ptr<core::runtime::RgbdSource> camera_;
  cv::Mat object_template_;
  std::atomic<bool> sim_base_started_{false};
  std::atomic<std::uint64_t> sim_base_frames_in_{0};
  std::atomic<double> sim_base_max_rpm_{0.0};
  std::atomic<bool> sim_base_enabled_{false};
  // Last, so it stops and joins first, before the bus it steps is destroyed; a jthread joins in
  // its destructor, so no exception path can destroy it joinable (std::terminate).
  std::jthread sim_base_thread_;
};

}  // namespace labmm::firmware
