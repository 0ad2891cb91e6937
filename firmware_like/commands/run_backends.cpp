#include "commands/run_backends.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>
#include <utility>

#include <opencv2/imgcodecs.hpp>

#include "commands/threaded_rgbd_source.hpp"
#include "labmm/drivers/camera/capture_source.hpp"
#include "labmm/drivers/camera/depth_pairing_source.hpp"
#include "labmm/drivers/camera/recorded_sequence_source.hpp"
#include "labmm/drivers/gripper/hande_config.hpp"
#include "labmm/drivers/gripper/hande_registers.hpp"
#include "labmm/drivers/gripper/modbus_rtu_port.hpp"
#include "labmm/drivers/linux/monotonic_clock.hpp"
#include "labmm/drivers/linux/pty_pair.hpp"
#include "labmm/drivers/linux/socketcan_port.hpp"
#include "labmm/drivers/linux/socketpair_can_port.hpp"
#include "labmm/drivers/linux/tcp_client_stream.hpp"
#include "labmm/drivers/linux/tcp_listener.hpp"
#include "labmm/drivers/linux/tcp_server_stream.hpp"
#include "labmm/drivers/linux/v4l2_depth_capture.hpp"
#include "labmm/drivers/sim/hande/hande_server_thread.hpp"
#include "labmm/drivers/sim/puma/sim_puma_bus.hpp"

namespace labmm::firmware {

namespace rt = core::runtime;
namespace lx = drivers::linux;

namespace {

// CaptureSource delivers a frame only after a (blocking) grab(): this adapter grabs in
// try_next(), which ThreadedRgbdSource calls from its own thread. The frame keeps the driver's
// stamp (CLOCK_MONOTONIC), which the depth pairing compares with the depth stream's; a backend
// without one gets the arrival time on the same clock.
class GrabbingCapture final : public rt::RgbdSource {
 public:
  explicit GrabbingCapture(std::unique_ptr<drivers::camera::CaptureSource> c)
      : capture_(std::move(c)) {}
  rt::FrameStatus try_next(rt::RgbdFrame& frame) override {
    if (!capture_->grab()) return rt::FrameStatus::kError;
    const rt::FrameStatus st = capture_->try_next(frame);
    if (st == rt::FrameStatus::kOk && frame.stamp_ns == 0) frame.stamp_ns = clock_.now_ns();
    return st;
  }

 private:
  std::unique_ptr<drivers::camera::CaptureSource> capture_;
  lx::MonotonicClock clock_;
};

// The depth camera's 16-bit V4L2 node as the pairing's DepthStream. A driver whose stamps are
// not CLOCK_MONOTONIC cannot be compared with the colour stream's: its frames get their
// dequeue time instead (late by the delivery latency, which max_skew_ms then has to cover).
class V4l2DepthStream final : public drivers::camera::DepthStream {
 public:
  explicit V4l2DepthStream(lx::V4l2DepthOptions o) : capture_(std::move(o)) {}
  lx::V4l2DepthCapture& capture() { return capture_; }
  drivers::camera::DepthStatus next(drivers::camera::DepthFrame16& out, int timeout_ms) override {
    lx::V4l2DepthFrame f;
    // A frame the driver flags V4L2_BUF_FLAG_ERROR (a damaged USB transfer) is skipped: the
    // next one already queued is taken instead, or none.
    for (int wait = timeout_ms;; wait = 0) {
      switch (capture_.next(f, wait)) {
        case lx::V4l2Status::kTimeout:
          return drivers::camera::DepthStatus::kTimeout;
        case lx::V4l2Status::kError:
          return drivers::camera::DepthStatus::kError;
        case lx::V4l2Status::kOk:
          break;
      }
      if (!f.error_flag) break;
    }
    out.image = {f.data, f.width, f.height, f.stride_bytes, 0.001};
    out.stamp_ns = f.monotonic_stamp ? f.stamp_ns : clock_.now_ns();
    out.sequence = f.sequence;
    return drivers::camera::DepthStatus::kOk;
  }

 private:
  lx::V4l2DepthCapture capture_;
  lx::MonotonicClock clock_;
};

// The colour source paired with the depth camera's 16-bit node (robot.camera.depth_device).
std::unique_ptr<rt::RgbdSource> paired_with_depth(const config::RobotCameraConfig& c,
                                                  std::unique_ptr<rt::RgbdSource> colour) {
  // Registered already: the depth has the colour image's size, pixel for pixel. Otherwise the
  // depth camera's own size, reprojected into colour after pairing.
  const config::RobotCameraConfig::DepthRegistration& dr = c.depth_registration;
  const int depth_w = c.register_depth ? dr.width_px : c.width_px;
  const int depth_h = c.register_depth ? dr.height_px : c.height_px;
  lx::V4l2DepthOptions o;
  o.device = c.depth_device;
  o.width_px = depth_w;
  o.height_px = depth_h;
  o.fps = c.fps;
  auto depth = std::make_unique<V4l2DepthStream>(o);
  lx::V4l2DepthCapture& cap = depth->capture();
  if (!cap.open()) throw DeviceError("robot.camera.depth_device: " + cap.error());
  std::fprintf(stderr,
               "labmm run: depth %s ('%s', %s): %s %dx%d at %.1f fps, %.5f m per count, paired "
               "within %.1f ms, %s\n",
               c.depth_device.c_str(), cap.card().c_str(), cap.driver().c_str(),
               lx::fourcc_text(cap.pixel_format()).c_str(), depth_w, depth_h, cap.fps(),
               c.depth_unit_m, c.max_skew_ms,
               c.register_depth ? "reprojected into colour" : "registered by the camera");
  drivers::camera::DepthPairingConfig pc;
  pc.width_px = depth_w;
  pc.height_px = depth_h;
  pc.depth_unit_m = c.depth_unit_m;
  pc.max_skew_ns = static_cast<std::int64_t>(std::llround(c.max_skew_ms * 1e6));
  // Long enough for the next depth frame to be delivered (a frame and a half), short enough
  // that a stalled depth stream costs the colour stream one frame, not many.
  pc.wait_ms = static_cast<int>(std::ceil(1.5 * 1000.0 / c.fps));
  std::unique_ptr<drivers::camera::DepthRegistration> registration;
  if (c.register_depth) {
    drivers::camera::DepthRegistrationConfig rc;
    rc.depth_intrinsics = {dr.fx_px, dr.fy_px, dr.cx_px, dr.cy_px};
    rc.depth_width_px = dr.width_px;
    rc.depth_height_px = dr.height_px;
    rc.colour_intrinsics = {c.fx_px, c.fy_px, c.cx_px, c.cy_px};
    rc.colour_width_px = c.width_px;
    rc.colour_height_px = c.height_px;
    rc.colour_T_depth = dr.colour_T_depth;
    registration = std::make_unique<drivers::camera::DepthRegistration>(rc);
  }
  return std::make_unique<drivers::camera::DepthPairingSource>(std::move(colour), std::move(depth),
                                                               pc, std::move(registration));
}

}  // namespace

RunBackends::RunBackends(const config::RobotConfig& config, const rt::Clock& clock)
    : config_(config),
      clock_(clock),
      bring_up_timeout_ns_(
          static_cast<std::int64_t>(std::llround(config.bring_up_timeout_s * 1e9))) {
  const config::RobotObjectConfig& target = config.objects.front();
  object_template_ = cv::imread(target.template_path, cv::IMREAD_COLOR);
  if (object_template_.empty()) {
    throw DeviceError("robot.objects[0].template: cannot read '" + target.template_path + "'");
  }
}

RunBackends::~RunBackends() = default;

void RunBackends::open_arm(const config::RobotArmConfig& arm) {
  const auto port = [&](int p) { return static_cast<std::uint16_t>(p + arm.port_offset); };
  rtde_ = std::make_unique<lx::TcpClientStream>(arm.host, port(30004));
  primary_ = std::make_unique<lx::TcpClientStream>(arm.host, port(30001));
  dashboard_ = std::make_unique<lx::TcpClientStream>(arm.host, port(29999));
  // The PC's servers bind listen_host (pc_host unless set; 0.0.0.0 behind NAT) and take only
  // the controller's address (accept_from), so nobody else can take or stall them.
  const auto server = [&](int p) {
    return std::make_unique<lx::TcpServerStream>(arm.listen_host, port(p), arm.accept_from);
  };
  reverse_ = server(50001);
  trajectory_ = server(50003);
  script_command_ = server(50004);
  if (!arm.headless) {
    script_sender_ = server(50002);
  }
  ur_config_.script.pc_host = arm.pc_host;
  ur_config_.script.reverse_port = port(50001);
  ur_config_.script.trajectory_port = port(50003);
  ur_config_.script.script_command_port = port(50004);
  ur_config_.script.steptime_s = arm.model == "ur5" ? 0.008 : 0.002;
  ur_config_.headless = arm.headless;
  ur_config_.read_timeout_ms = arm.read_timeout_ms;
  for (lx::TcpServerStream* s :
       {reverse_.get(), trajectory_.get(), script_command_.get(), script_sender_.get()}) {
    if (s == nullptr) continue;
    const rt::OpenStatus st = s->open_step();  // binds and listens now, so a taken port fails here
    if (st == rt::OpenStatus::kUnreachable) {
      // accept_from defaults to the arm's host: a host that does not resolve is the arm's fault.
      std::uint32_t addr_be = 0;
      if (arm.accept_from == arm.host && !lx::resolve_ipv4(arm.host, addr_be)) {
        throw DeviceError("robot.arm.host: '" + arm.host + "' cannot be resolved (no such host)");
      }
      throw DeviceError("robot.arm.listen_host / accept_from: '" + arm.listen_host + "' / '" +
                        arm.accept_from + "' do not resolve to IPv4 addresses");
    }
    if (st == rt::OpenStatus::kError && s->last_errno() == EADDRNOTAVAIL) {
      throw DeviceError("robot.arm.listen_host: '" + arm.listen_host +
                        "' is not an address of this PC (set listen_host: 0.0.0.0 behind NAT)");
    }
    if (st == rt::OpenStatus::kError) {
      throw DeviceError("robot.arm.port_offset: cannot listen on port " +
                        std::to_string(s->port()) + " (errno " + std::to_string(s->last_errno()) +
                        ")");
    }
  }
}

void RunBackends::bring_up() {
  open_arm(config_.arm);
  bring_up_arm(config_.arm);
  std::fprintf(stderr, "labmm run: arm %s answers\n", config_.arm.host.c_str());
  open_gripper(config_.gripper);
  std::fprintf(stderr, "labmm run: gripper answers\n");
  open_camera(config_.camera, clock_);
  std::fprintf(stderr, "labmm run: camera delivers frames\n");
  open_base(config_.base);
}

namespace {

constexpr std::chrono::milliseconds kBringUpPoll{2};

std::string seconds_text(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f s", s);
  return buf;
}

const char* open_status_text(rt::OpenStatus st, int err) {
  switch (st) {
    case rt::OpenStatus::kRefused:
      return "refused the connection (nothing listens there)";
    case rt::OpenStatus::kUnreachable:
      return err == 0 ? "cannot be resolved (no such host)" : "is unreachable";
    default:
      return "cannot be connected to";
  }
}

}  // namespace

void RunBackends::bring_up_arm(const config::RobotArmConfig& arm) {
  // The UR driver connects from the arm task without blocking and retries for ever; here the
  // controller must first accept all three client channels and the dashboard must greet, each
  // within the timeout, or the run stops before anything moves. The driver then opens its own
  // connections (its start closes these).
  const std::int64_t deadline_ns = clock_.now_ns() + bring_up_timeout_ns_;
  const std::pair<lx::TcpClientStream*, const char*> channels[] = {
      {rtde_.get(), "RTDE"},
      {primary_.get(), "primary interface"},
      {dashboard_.get(), "dashboard"}};
  for (const auto& [stream, name] : channels) {
    const std::string where =
        "robot.arm.host: " + arm.host + ":" + std::to_string(stream->port()) + " (" + name + ")";
    for (;;) {
      const rt::OpenStatus st = stream->open_step();
      if (st == rt::OpenStatus::kConnected) break;
      if (st != rt::OpenStatus::kInProgress) {
        throw DeviceError(where + " " + open_status_text(st, stream->last_errno()) +
                          (stream->last_errno() != 0
                               ? " (errno " + std::to_string(stream->last_errno()) + ")"
                               : std::string()));
      }
      if (clock_.now_ns() > deadline_ns) {
        throw DeviceError(where + " does not accept the connection within " +
                          seconds_text(config_.bring_up_timeout_s));
      }
      std::this_thread::sleep_for(kBringUpPoll);
    }
  }
  // A port that accepts is not yet a UR controller: its dashboard greets every new client.
  std::string greeting;
  for (;;) {
    std::array<std::byte, 256> buf{};
    const rt::IoResult r = dashboard_->read_some(buf);
    if (r.status == rt::IoStatus::kOk) {
      for (std::size_t i = 0; i < r.bytes; ++i) greeting += static_cast<char>(buf[i]);
      if (greeting.find('\n') != std::string::npos) break;
      if (greeting.size() > 4096) break;
    } else if (r.status != rt::IoStatus::kWouldBlock) {
      throw DeviceError("robot.arm.host: " + arm.host + ":" + std::to_string(dashboard_->port()) +
                        " (dashboard) closed the connection without a greeting");
    }
    if (clock_.now_ns() > deadline_ns) {
      throw DeviceError("robot.arm.host: " + arm.host + ":" + std::to_string(dashboard_->port()) +
                        " (dashboard) accepts but does not answer within " +
                        seconds_text(config_.bring_up_timeout_s));
    }
    std::this_thread::sleep_for(kBringUpPoll);
  }
  rtde_->close();
  primary_->close();
  dashboard_->close();
}

void RunBackends::open_base(const config::RobotBaseConfig& base) {
  base_config_.interface.fill('\0');
  base.can_interface.copy(base_config_.interface.data(), base_config_.interface.size() - 1);
  if (base.backend == "socketcan") {
    lx::CanPortOptions o;
    o.set_interface(base.can_interface.c_str());
    socketcan_ = std::make_unique<lx::SocketCanPort>(o);
    if (!socketcan_->open()) {
      throw DeviceError("robot.base.can_interface: cannot open '" + base.can_interface +
                        "' (errno " + std::to_string(socketcan_->last_errno()) + ")");
    }
    return;
  }
  host_can_ = std::make_unique<lx::SocketpairCanPort>();
  drive_can_ = std::make_unique<lx::SocketpairCanPort>();
  if (!lx::SocketpairCanPort::connect(*host_can_, *drive_can_)) {
    throw DeviceError("robot.base.backend: cannot create the simulated CAN bus");
  }
  sim_bus_ = std::make_unique<drivers::sim::puma::SimPumaBus>(*drive_can_, base_config_);
  // The simulated drives on their own thread at 1 kHz of wall time; they share nothing with
  // the executive but the socketpair, which is what a real bus would be. What they receive is
  // kept for simulated_base().
  sim_base_started_ = true;
  sim_base_thread_ = std::jthread([this](std::stop_token stop) {
    lx::MonotonicClock clock;
    std::int64_t t = clock.now_ns();
    while (!stop.stop_requested()) {
      sim_bus_->step(clock.now_ns());
      double rpm = sim_base_max_rpm_.load(std::memory_order_relaxed);
      bool enabled = false;
      for (std::size_t w = 0; w < 4; ++w) {
        rpm = std::max(rpm, std::abs(sim_bus_->drive(w).setpoint_rpm()));
        enabled = enabled || sim_bus_->drive(w).enabled();
      }
      sim_base_max_rpm_.store(rpm, std::memory_order_relaxed);
      if (enabled) sim_base_enabled_.store(true, std::memory_order_relaxed);
      sim_base_frames_in_.store(sim_bus_->stats().frames_in, std::memory_order_relaxed);
      t += 1'000'000;
      clock.sleep_until_ns(t);
    }
  });
}

void RunBackends::open_gripper(const config::RobotGripperConfig& g) {
  drivers::gripper::HandeConfig hc;
  hc.device = g.port;
  hc.baud = g.baud;
  hc.slave_id = static_cast<std::uint8_t>(g.slave_id);
  if (g.backend == "simulated") {
    std::string error;
    pty_ = lx::PtyPair::open(error);
    if (!pty_) throw DeviceError("robot.gripper.backend: simulated Hand-E: " + error);
    sim_hande_ = std::make_unique<drivers::sim::HandeServerThread>(
        *pty_, drivers::sim::SimulatedHandeConfig{}, hc.slave_id);
    hc.device = pty_->slave_path();
    const double width_m = g.simulated_object_width_m;
    sim_hande_->with(
        [&](drivers::sim::SimulatedHande& h, auto&, auto&) { h.set_object_width_m(width_m); });
  }
  std::string error;
  gripper_ = drivers::gripper::ModbusRtuPort::open(hc, error);
  if (!gripper_) throw DeviceError("robot.gripper.port: " + error);
  // One status read must come back: a serial port with nothing (or something else) on it opens
  // just as well as one with the Hand-E.
  const std::int64_t deadline_ns = clock_.now_ns() + bring_up_timeout_ns_;
  rt::RegisterRequest status;
  status.op = rt::RegisterOp::kReadHolding;
  status.address = drivers::gripper::kStatusAddress;
  status.count = drivers::gripper::kBlockRegisters;
  rt::RegisterReply reply;
  reply.status = rt::RegisterStatus::kTimeout;
  while (reply.status != rt::RegisterStatus::kOk && clock_.now_ns() <= deadline_ns) {
    if (!gripper_->busy()) gripper_->try_start(status, clock_.now_ns());
    std::this_thread::sleep_for(kBringUpPoll);
    gripper_->try_complete(reply, clock_.now_ns());
  }
  while (gripper_->busy() && !gripper_->try_complete(reply, clock_.now_ns())) {
    std::this_thread::sleep_for(kBringUpPoll);  // bounded by the response timeout
  }
  if (reply.status != rt::RegisterStatus::kOk) {
    throw DeviceError("robot.gripper.port: the Hand-E (slave " + std::to_string(g.slave_id) +
                      " on '" + hc.device + "') does not answer a status read within " +
                      seconds_text(config_.bring_up_timeout_s));
  }
}

void RunBackends::open_camera(const config::RobotCameraConfig& c, const rt::Clock& clock) {
  const rt::PinholeIntrinsics k{c.fx_px, c.fy_px, c.cx_px, c.cy_px};
  const auto period_ns = static_cast<std::int64_t>(1e9 / c.fps);
  std::unique_ptr<rt::RgbdSource> inner;
  if (c.backend == "recorded") {
    drivers::camera::RecordedSequenceConfig rc;
    rc.folder = c.recorded_dir;
    rc.period_ns = period_ns;
    // The recording plays on the executive's clock from now: its frames' stamps are exposure
    // times that the perception compares with the arm's.
    rc.first_stamp_ns = clock.now_ns();
    rc.intrinsics = k;
    rc.loop = c.loop;
    rc.depth_unit_m = c.depth_unit_m;
    inner = std::make_unique<drivers::camera::RecordedSequenceSource>(rc);
  } else {
    drivers::camera::CaptureConfig cc;
    cc.path = c.colour_device;
    cc.width_px = c.width_px;
    cc.height_px = c.height_px;
    cc.fps = c.fps;
    cc.intrinsics = k;
    auto capture = std::make_unique<drivers::camera::CaptureSource>(cc);
    if (!capture->open()) {
      throw DeviceError("robot.camera.colour_device: cannot open '" + c.colour_device + "'");
    }
    inner = std::make_unique<GrabbingCapture>(std::move(capture));
    if (!c.depth_device.empty()) inner = paired_with_depth(c, std::move(inner));
  }
  auto threaded = std::make_unique<ThreadedRgbdSource>(std::move(inner), clock, period_ns,
                                                       c.width_px, c.height_px);
  // The first frame of the configured size (a frame of another size is dropped, never
  // published) shows the camera delivers what the perception expects.
  const std::int64_t deadline_ns = clock_.now_ns() + bring_up_timeout_ns_;
  while (threaded->frames_published() == 0) {
    const std::string device = c.backend == "recorded"
                                   ? "robot.camera.recorded_dir: '" + c.recorded_dir + "'"
                                   : "robot.camera.colour_device: '" + c.colour_device + "'";
    if (threaded->stopped()) throw DeviceError(device + " failed before its first frame");
    if (clock_.now_ns() > deadline_ns) {
      throw DeviceError(device + " delivers no " + std::to_string(c.width_px) + "x" +
                        std::to_string(c.height_px) + " frame within " +
                        std::to_string(config_.bring_up_timeout_s) + " s (" +
                        std::to_string(threaded->frames_dropped()) + " of another size)");
    }
    std::this_thread::sleep_for(kBringUpPoll);
  }
  camera_ = std::move(threaded);
}

std::optional<RunBackends::SimulatedGripperView> RunBackends::simulated_gripper() {
  if (!sim_hande_) return std::nullopt;
  SimulatedGripperView v;
  sim_hande_->with([&](drivers::sim::SimulatedHande& h, auto&, auto&) {
    v.activate = h.command().activate;
    v.go_to = h.command().go_to;
    v.position = h.command().position;
    v.opening_m = h.opening_m();
  });
  return v;
}

std::optional<RunBackends::SimulatedBaseView> RunBackends::simulated_base() const {
  if (config_.base.backend != "simulated") return std::nullopt;
  SimulatedBaseView v;
  v.started = sim_base_started_.load();
  v.frames_in = sim_base_frames_in_.load();
  v.max_abs_setpoint_rpm = sim_base_max_rpm_.load();
  v.any_enabled = sim_base_enabled_.load();
  return v;
}

MissionBackends RunBackends::mission_backends() {
  core::vision::CameraIntrinsics k;
  k.fx_px = config_.camera.fx_px;
  k.fy_px = config_.camera.fy_px;
  k.cx_px = config_.camera.cx_px;
  k.cy_px = config_.camera.cy_px;
  k.width_px = config_.camera.width_px;
  k.height_px = config_.camera.height_px;
  rt::CanPort& can =
      socketcan_ ? static_cast<rt::CanPort&>(*socketcan_) : static_cast<rt::CanPort&>(*host_can_);
  return MissionBackends{
      can,
      base_config_,
      drivers::ur::UrDriverStreams{*rtde_, *primary_, *dashboard_, *reverse_, *trajectory_,
                                   *script_command_, script_sender_.get()},
      ur_config_,
      *gripper_,
      *camera_,
      k,
      object_template_,
      config_.objects.front().width_m,
      config_.objects.front().height_m,
      config_.flange_T_camera,
      config_.base_T_arm};
}

}  // namespace labmm::firmware
