#include "labmm/drivers/ur/control_codec.hpp"

#include <cmath>

#include "labmm/drivers/ur/wire.hpp"

namespace labmm::drivers::ur::control {

std::int32_t to_fixed(double v, double mult) {
  const double s = std::round(v * mult);
  if (!(s == s)) {
    return 0;
  }
  if (s >= 2147483647.0) {
    return 2147483647;
  }
  if (s <= -2147483648.0) {
    return -2147483647 - 1;
  }
  return static_cast<std::int32_t>(s);
}

std::size_t write_reverse(std::span<std::byte> out, const ReverseMessage& m) {
  BeWriter w(out);
  w.i32(m.read_timeout_ms);
  // FORWARD and FREEDRIVE carry plain integers (action, point count), not scaled values.
  const bool raw = m.mode == ControlMode::kForward || m.mode == ControlMode::kFreedrive;
  for (double v : m.values) {
    w.i32(raw ? to_fixed(v, 1.0) : to_fixed(v, kMultJointState));
  }
  w.i32(static_cast<std::int32_t>(m.mode));
  return w.ok() ? w.size() : 0;
}

std::optional<ReverseMessage> parse_reverse(std::span<const std::byte> in) {
  if (in.size() != kReverseBytes) {
    return std::nullopt;
  }
  BeReader r(in);
  ReverseMessage m;
  m.read_timeout_ms = r.i32();
  std::array<std::int32_t, 6> raw{};
  for (auto& v : raw) {
    v = r.i32();
  }
  const std::int32_t mode = r.i32();
  if (mode < -2 || mode > 8) {
    return std::nullopt;
  }
  m.mode = static_cast<ControlMode>(mode);
  const bool plain = m.mode == ControlMode::kForward || m.mode == ControlMode::kFreedrive;
  for (std::size_t i = 0; i < 6; ++i) {
    m.values[i] = plain ? static_cast<double>(raw[i]) : raw[i] / kMultJointState;
  }
  return m;
}

std::size_t write_trajectory_point(std::span<std::byte> out, const TrajectoryPoint& p) {
  BeWriter w(out);
  for (double v : p.target) {
    w.i32(to_fixed(v, kMultJointState));
  }
  for (double v : p.block2) {
    w.i32(to_fixed(v, kMultJointState));
  }
  for (double v : p.block3) {
    w.i32(to_fixed(v, kMultJointState));
  }
  w.i32(to_fixed(p.duration_s, kMultTime));
  w.i32(to_fixed(p.blend_radius_m, kMultJointState));
  w.i32(p.motion_type);
  return w.ok() ? w.size() : 0;
}

std::optional<TrajectoryPoint> parse_trajectory_point(std::span<const std::byte> in) {
  if (in.size() != kTrajectoryPointBytes) {
    return std::nullopt;
  }
  BeReader r(in);
  TrajectoryPoint p;
  for (double& v : p.target) {
    v = r.i32() / kMultJointState;
  }
  for (double& v : p.block2) {
    v = r.i32() / kMultJointState;
  }
  for (double& v : p.block3) {
    v = r.i32() / kMultJointState;
  }
  p.duration_s = r.i32() / kMultTime;
  p.blend_radius_m = r.i32() / kMultJointState;
  p.motion_type = r.i32();
  return p;
}

std::size_t write_script_command(std::span<std::byte> out, const ScriptCommand& c) {
  BeWriter w(out);
  w.i32(c.command);
  for (double v : c.args) {
    w.i32(to_fixed(v, kMultJointState));
  }
  return w.ok() ? w.size() : 0;
}

std::optional<ScriptCommand> parse_script_command(std::span<const std::byte> in) {
  if (in.size() != kScriptCommandBytes) {
    return std::nullopt;
  }
  BeReader r(in);
  ScriptCommand c;
  c.command = r.i32();
  if (c.command < 0 || c.command > 12) {
    return std::nullopt;
  }
  for (double& v : c.args) {
    v = r.i32() / kMultJointState;
  }
  return c;
}

std::size_t write_result(std::span<std::byte> out, std::int32_t result) {
  BeWriter w(out);
  w.i32(result);
  return w.ok() ? w.size() : 0;
}

std::optional<std::int32_t> parse_result(std::span<const std::byte> in) {
  if (in.size() != kResultBytes) {
    return std::nullopt;
  }
  BeReader r(in);
  return r.i32();
}

}  // namespace labmm::drivers::ur::control
