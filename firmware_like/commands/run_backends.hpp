#pragma once
// The robot's hal endpoints for `labmm run`, built from a checked RobotConfig: the UR driver's
// TCP streams (robot ports + the PC's reverse servers, all shifted by port_offset), the wheel
// drives' CAN port (SocketCAN, or the simulated Puma drives on a socketpair bus, stepped by a
// thread), the gripper's register port (libmodbus RTU on the serial device, or the simulated
// Hand-E behind a pseudo-terminal, so the real RTU code runs either way) and the camera (V4L2
// capture or a recorded sequence) behind a thread. `mission_backends()` hands them to the
// MissionSystem. Opening failures throw DeviceError (exit 1: a device that does not answer).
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

 private:
  void open_arm(const config::RobotArmConfig& arm);
  void open_base(const config::RobotBaseConfig& base);
  void open_gripper(const config::RobotGripperConfig& gripper);
  void open_camera(const config::RobotCameraConfig& camera, const core::runtime::Clock& clock);

  const config::RobotConfig config_;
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
  std::atomic<bool> stop_{false};
  std::thread sim_base_thread_;
};

}  // namespace labmm::firmware
