#include "labmm/drivers/ur/primary_codec.hpp"

#include "labmm/drivers/ur/wire.hpp"

namespace labmm::drivers::ur::primary {
namespace {

void read6(BeReader& r, std::array<double, 6>& a) {
  for (auto& x : a) {
    x = r.f64();
  }
}
void write6(BeWriter& w, const std::array<double, 6>& a) {
  for (double x : a) {
    w.f64(x);
  }
}

template <typename Body>
std::size_t package(std::span<std::byte> out, std::uint8_t type, Body&& body) {
  BeWriter w(out);
  w.u32(0);
  w.u8(type);
  body(w);
  if (!w.ok()) {
    return 0;
  }
  w.patch_u32(0, static_cast<std::uint32_t>(w.size()));
  return w.size();
}

template <typename Body>
void sub_package(BeWriter& w, std::uint8_t subtype, Body&& body) {
  const std::size_t at = w.size();
  w.u32(0);
  w.u8(subtype);
  body(w);
  w.patch_u32(at, static_cast<std::uint32_t>(w.size() - at));
}

template <typename Body>
std::size_t message(std::span<std::byte> out, std::uint64_t ts, std::uint8_t msg_type,
                    Body&& body) {
  return package(out, kRobotMessage, [&](BeWriter& w) {
    w.u64(ts);
    w.i8(-2);  // source: controller
    w.u8(msg_type);
    body(w);
  });
}

}  // namespace

FrameResult next_frame(std::span<const std::byte> buf, FrameView& f, std::size_t& consumed) {
  consumed = 0;
  if (buf.size() < kHeaderBytes) {
    return FrameResult::kNeedMore;
  }
  BeReader r(buf);
  const std::int32_t size = r.i32();
  const std::uint8_t type = r.u8();
  if (size < static_cast<std::int32_t>(kHeaderBytes) ||
      static_cast<std::size_t>(size) > kMaxFrameBytes) {
    return FrameResult::kInvalid;
  }
  const auto n = static_cast<std::size_t>(size);
  if (buf.size() < n) {
    return FrameResult::kNeedMore;
  }
  f.type = type;
  f.payload = buf.subspan(kHeaderBytes, n - kHeaderBytes);
  consumed = n;
  return FrameResult::kFrame;
}

std::optional<RobotModeData> parse_robot_mode_data(std::span<const std::byte> body) {
  BeReader r(body);
  RobotModeData m;
  m.timestamp = r.u64();
  m.real_robot_connected = r.u8() != 0;
  m.real_robot_enabled = r.u8() != 0;
  m.power_on = r.u8() != 0;
  m.estopped = r.u8() != 0;
  m.protective_stopped = r.u8() != 0;
  m.program_running = r.u8() != 0;
  m.program_paused = r.u8() != 0;
  m.robot_mode = r.i8();
  m.control_mode = r.u8();
  m.target_speed_fraction = r.f64();
  m.speed_scaling = r.f64();
  m.target_speed_fraction_limit = r.f64();
  if (!r.ok()) {
    return std::nullopt;  // any remainder is newer firmware's and ignored
  }
  return m;
}

std::optional<ConfigurationData> parse_configuration_data(std::span<const std::byte> body) {
  BeReader r(body);
  ConfigurationData c;
  for (std::size_t i = 0; i < 6; ++i) {
    c.joint_min_rad[i] = r.f64();
    c.joint_max_rad[i] = r.f64();
  }
  for (std::size_t i = 0; i < 6; ++i) {
    c.joint_vmax_rad_s[i] = r.f64();
    c.joint_amax_rad_s2[i] = r.f64();
  }
  c.v_joint_default = r.f64();
  c.a_joint_default = r.f64();
  c.v_tool_default = r.f64();
  c.a_tool_default = r.f64();
  c.eq_radius = r.f64();
  read6(r, c.dh_a_m);
  read6(r, c.dh_d_m);
  read6(r, c.dh_alpha_rad);
  read6(r, c.dh_theta_rad);
  c.masterboard_version = r.i32();
  c.controller_box_type = r.i32();
  c.robot_type = r.i32();
  c.robot_sub_type = r.i32();
  if (!r.ok()) {
    return std::nullopt;
  }
  return c;
}

std::optional<KinematicsInfo> parse_kinematics_info(std::span<const std::byte> body) {
  BeReader r(body);
  KinematicsInfo k;
  for (auto& c : k.checksum) {
    c = r.u32();
  }
  read6(r, k.dh_theta_rad);
  read6(r, k.dh_a_m);
  read6(r, k.dh_d_m);
  read6(r, k.dh_alpha_rad);
  k.calibration_status = r.u32();
  if (!r.ok()) {
    return std::nullopt;
  }
  return k;
}

bool parse_robot_state(std::span<const std::byte> payload, RobotState& out) {
  std::size_t pos = 0;
  while (pos < payload.size()) {
    BeReader r(payload.subspan(pos));
    const std::uint32_t len = r.u32();
    const std::uint8_t sub = r.u8();
    if (!r.ok() || len < kHeaderBytes || len > payload.size() - pos) {
      return false;
    }
    const auto body = payload.subspan(pos + kHeaderBytes, len - kHeaderBytes);
    switch (sub) {
      case kRobotModeData:
        if (auto m = parse_robot_mode_data(body)) {
          out.mode = *m;
          out.has_mode = true;
        } else {
          return false;
        }
        break;
      case kConfigurationData:
        if (auto c = parse_configuration_data(body)) {
          out.config = *c;
          out.has_config = true;
        } else {
          return false;
        }
        break;
      case kKinematicsInfo:
        if (auto k = parse_kinematics_info(body)) {
          out.kinematics = *k;
          out.has_kinematics = true;
        } else {
          return false;
        }
        break;
      default:
        break;  // skipped by length
    }
    pos += len;
  }
  return true;
}

std::optional<RobotMessage> parse_robot_message(std::span<const std::byte> payload) {
  BeReader r(payload);
  RobotMessage m;
  m.timestamp = r.u64();
  m.source = r.i8();
  m.type = r.u8();
  if (!r.ok()) {
    return std::nullopt;
  }
  m.body = payload.subspan(r.position());
  return m;
}

std::optional<VersionMessage> parse_version(std::span<const std::byte> body) {
  BeReader r(body);
  VersionMessage v;
  const std::int8_t len = r.i8();
  if (len < 0) {
    return std::nullopt;
  }
  v.project_name = r.text(static_cast<std::size_t>(len));
  v.major = r.u8();
  v.minor = r.u8();
  v.bugfix = r.i32();
  v.build = r.i32();
  v.build_date = r.rest();
  if (!r.ok()) {
    return std::nullopt;
  }
  return v;
}

std::optional<KeyMessage> parse_key(std::span<const std::byte> body) {
  BeReader r(body);
  KeyMessage k;
  k.code = r.i32();
  k.argument = r.i32();
  k.title = r.text(r.u8());
  k.text = r.rest();
  if (!r.ok()) {
    return std::nullopt;
  }
  return k;
}

std::optional<ErrorCodeMessage> parse_error_code(std::span<const std::byte> body) {
  BeReader r(body);
  ErrorCodeMessage e;
  e.code = r.i32();
  e.argument = r.i32();
  e.level = r.i32();
  e.data_type = r.u32();
  e.data = r.u32();
  e.text = r.rest();
  if (!r.ok()) {
    return std::nullopt;
  }
  return e;
}

std::optional<RuntimeExceptionMessage> parse_runtime_exception(std::span<const std::byte> body) {
  BeReader r(body);
  RuntimeExceptionMessage e;
  e.line = r.u32();
  e.column = r.u32();
  e.text = r.rest();
  if (!r.ok()) {
    return std::nullopt;
  }
  return e;
}

std::size_t write_robot_state(std::span<std::byte> out, const RobotModeData& m,
                              const ConfigurationData* c, const KinematicsInfo* k) {
  return package(out, kRobotState, [&](BeWriter& w) {
    sub_package(w, kRobotModeData, [&](BeWriter& b) {
      b.u64(m.timestamp);
      b.u8(m.real_robot_connected);
      b.u8(m.real_robot_enabled);
      b.u8(m.power_on);
      b.u8(m.estopped);
      b.u8(m.protective_stopped);
      b.u8(m.program_running);
      b.u8(m.program_paused);
      b.i8(m.robot_mode);
      b.u8(m.control_mode);
      b.f64(m.target_speed_fraction);
      b.f64(m.speed_scaling);
      b.f64(m.target_speed_fraction_limit);
    });
    if (k != nullptr) {
      sub_package(w, kKinematicsInfo, [&](BeWriter& b) {
        for (auto x : k->checksum) {
          b.u32(x);
        }
        write6(b, k->dh_theta_rad);
        write6(b, k->dh_a_m);
        write6(b, k->dh_d_m);
        write6(b, k->dh_alpha_rad);
        b.u32(k->calibration_status);
      });
    }
    if (c != nullptr) {
      sub_package(w, kConfigurationData, [&](BeWriter& b) {
        for (std::size_t i = 0; i < 6; ++i) {
          b.f64(c->joint_min_rad[i]);
          b.f64(c->joint_max_rad[i]);
        }
        for (std::size_t i = 0; i < 6; ++i) {
          b.f64(c->joint_vmax_rad_s[i]);
          b.f64(c->joint_amax_rad_s2[i]);
        }
        b.f64(c->v_joint_default);
        b.f64(c->a_joint_default);
        b.f64(c->v_tool_default);
        b.f64(c->a_tool_default);
        b.f64(c->eq_radius);
        write6(b, c->dh_a_m);
        write6(b, c->dh_d_m);
        write6(b, c->dh_alpha_rad);
        write6(b, c->dh_theta_rad);
        b.i32(c->masterboard_version);
        b.i32(c->controller_box_type);
        b.i32(c->robot_type);
        b.i32(c->robot_sub_type);
      });
    }
  });
}

std::size_t write_version(std::span<std::byte> out, std::uint64_t ts, const VersionMessage& v) {
  return message(out, ts, kVersion, [&](BeWriter& w) {
    const auto name = v.project_name.substr(0, 127);
    w.i8(static_cast<std::int8_t>(name.size()));
    w.text(name);
    w.u8(v.major);
    w.u8(v.minor);
    w.i32(v.bugfix);
    w.i32(v.build);
    w.text(v.build_date);
  });
}

std::size_t write_key(std::span<std::byte> out, std::uint64_t ts, const KeyMessage& k) {
  return message(out, ts, kKey, [&](BeWriter& w) {
    w.i32(k.code);
    w.i32(k.argument);
    const auto title = k.title.substr(0, 255);
    w.u8(static_cast<std::uint8_t>(title.size()));
    w.text(title);
    w.text(k.text);
  });
}

std::size_t write_error_code(std::span<std::byte> out, std::uint64_t ts,
                             const ErrorCodeMessage& e) {
  return message(out, ts, kErrorCode, [&](BeWriter& w) {
    w.i32(e.code);
    w.i32(e.argument);
    w.i32(e.level);
    w.u32(e.data_type);
    w.u32(e.data);
    w.text(e.text);
  });
}

std::size_t write_runtime_exception(std::span<std::byte> out, std::uint64_t ts,
                                    const RuntimeExceptionMessage& e) {
  return message(out, ts, kRuntimeException, [&](BeWriter& w) {
    w.u32(e.line);
    w.u32(e.column);
    w.text(e.text);
  });
}

}  // namespace labmm::drivers::ur::primary
