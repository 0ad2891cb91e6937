#include "labmm/drivers/sim/ur_emulator/rtde_server.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "labmm/drivers/ur/wire.hpp"

namespace labmm::drivers::sim {

namespace rtde = ur::rtde;
using core::runtime::IoStatus;
using core::runtime::OpenStatus;

RtdeServer::RtdeServer(core::runtime::ConnectableStream& stream, ControllerIo& io,
                       rtde::ControllerVersion version, double max_rate_hz, RtdeInputOwners& owners)
    : stream_(stream), io_(io), version_(version), max_rate_hz_(max_rate_hz), owners_(owners) {}

RtdeServer::~RtdeServer() {
  owners_.release(this);
}

void RtdeServer::close() {
  stream_.close();
  connected_ = false;
  streaming_ = false;
  owners_.release(this);
}

void RtdeServer::reset() {
  owners_.release(this);
  rx_.clear();
  tx_.clear();
  protocol_ = 1;
  outputs_.clear();
  input_count_ = 0;
  streaming_ = false;
  send_phase_ = 0.0;
}

void RtdeServer::step(bool may_accept) {
  if ((!connected_ && !may_accept) || stream_.open_step() != OpenStatus::kConnected) {
    if (connected_) {
      connected_ = false;
      streaming_ = false;
      owners_.release(this);
    }
    return;
  }
  if (!connected_) {
    reset();
    connected_ = true;
    idle_ = 0;
  }
  const std::size_t unread = rx_.data().size();
  if (rx_.fill(stream_) != IoStatus::kOk) {
    close();
    return;
  }
  bool active = rx_.data().size() > unread;
  for (int frames = 0; frames < kFramesPerCycle; ++frames) {
    rtde::FrameView f;
    std::size_t used = 0;
    const auto res = rtde::next_frame(rx_.data(), f, used);
    if (res == rtde::FrameResult::kNeedMore) {
      if (rx_.full()) {
        close();  // a frame larger than the controller accepts
        return;
      }
      break;
    }
    if (res == rtde::FrameResult::kInvalid) {
      close();
      return;
    }
    handle(f);
    rx_.consume(used);
  }
  if (streaming_) {
    send_phase_ += rate_hz_ / max_rate_hz_;
    if (send_phase_ >= 1.0 - 1e-9) {
      send_phase_ -= 1.0;
      send_outputs();
    }
  }
  const std::size_t before = tx_.pending();
  if (tx_.flush(stream_) != IoStatus::kOk) {
    close();
    return;
  }
  active = active || tx_.pending() < before;
  idle_ = active ? 0 : idle_ + 1;
}

void RtdeServer::reply(std::size_t n) {
  if (n > 0) {
    tx_.append(std::span<const std::byte>(scratch_).first(n));
  }
}

void RtdeServer::refuse_setup(std::uint8_t type, std::string_view why) {
  reply(rtde::write_text_message(scratch_, protocol_, why, "RTDE", 1));
  reply(
      rtde::write_setup_reply(scratch_, type, type == rtde::kSetupInputs || protocol_ >= 2, 0, ""));
}

bool RtdeServer::setup_reply(std::uint8_t type, bool with_id, std::uint8_t id,
                             std::string_view types) {
  const std::size_t n = rtde::write_setup_reply(scratch_, type, with_id, id, types);
  if (n == 0) {
    // The list of types does not fit one package (many unknown names): the setup is refused
    // with a reply that fits, never left without one.
    if (type == rtde::kSetupOutputs) {
      outputs_.clear();
    }
    refuse_setup(type, "RTDE setup reply would exceed 4096 bytes; recipe refused");
    return false;
  }
  reply(n);
  return true;
}

void RtdeServer::handle(const rtde::FrameView& f) {
  switch (f.type) {
    case rtde::kRequestProtocolVersion: {
      const auto v = rtde::parse_protocol_version_request(f.payload);
      const bool ok = v && (*v == 1 || *v == 2);
      if (ok) {
        protocol_ = *v;
      }
      reply(rtde::write_accepted(scratch_, rtde::kRequestProtocolVersion, ok));
      break;
    }
    case rtde::kGetUrcontrolVersion:
      reply(rtde::write_urcontrol_version(scratch_, version_));
      break;
    case rtde::kSetupOutputs: {
      const auto req = rtde::parse_setup_outputs_request(f.payload, protocol_);
      if (!req) {
        break;
      }
      outputs_.clear();
      if (req->names.size() > ur::RtdeRecipe::kMaxNamesBytes) {
        refuse_setup(rtde::kSetupOutputs, "RTDE recipe names exceed 2048 bytes");
        break;
      }
      std::string types;
      bool all = true;
      bool fits = true;
      ur::for_each_csv(req->names, [&](std::string_view name) {
        if (!types.empty()) {
          types += ',';
        }
        const auto ref = ur::rtde_find_field(name);
        if (!ref) {
          types += "NOT_FOUND";
          all = false;
          return;
        }
        fits = outputs_.add(name) && fits;
        types += ur::rtde_type_name(ref->type);
      });
      // A recipe whose values would not fit one package could never be sent.
      fits = fits && outputs_.payload_bytes() + 4 <= rtde::kMaxFrameBytes;
      const double requested = req->frequency_hz;
      if (!fits || !std::isfinite(requested)) {
        // Nothing is set up, so a client never starts a stream that would send nothing.
        outputs_.clear();
        refuse_setup(rtde::kSetupOutputs, !fits ? "RTDE output recipe too large"
                                                : "RTDE output frequency is not a number");
        break;
      }
      if (!all) {
        outputs_.clear();
      } else {
        outputs_.id = 1;
      }
      rate_hz_ = (!(requested > 0.0) || requested > max_rate_hz_) ? max_rate_hz_ : requested;
      setup_reply(rtde::kSetupOutputs, protocol_ >= 2, all ? 1 : 0, types);
      break;
    }
    case rtde::kSetupInputs: {
      const std::string_view names(reinterpret_cast<const char*>(f.payload.data()),
                                   f.payload.size());
      if (names.size() > ur::RtdeRecipe::kMaxNamesBytes) {
        refuse_setup(rtde::kSetupInputs, "RTDE recipe names exceed 2048 bytes");
        break;
      }
      std::string types;
      ur::RtdeRecipe recipe;
      bool all = true;
      bool fits = true;
      ur::for_each_csv(names, [&](std::string_view name) {
        if (!types.empty()) {
          types += ',';
        }
        const auto ref = ur::rtde_find_field(name);
        const bool reserved = owners_.taken_by_other(name, this);
        if (!ref || !ref->input) {
          types += "NOT_FOUND";
          all = false;
        } else if (reserved) {
          types += "IN_USE";
          all = false;
        } else {
          fits = recipe.add(name) && fits;
          types += ur::rtde_type_name(ref->type);
        }
      });
      if (!fits) {
        refuse_setup(rtde::kSetupInputs, "RTDE input recipe too large");
        break;
      }
      const auto id =
          static_cast<std::uint8_t>(all && input_count_ < inputs_.size() ? input_count_ + 1 : 0);
      if (setup_reply(rtde::kSetupInputs, true, id, types) && id != 0) {
        recipe.id = id;
        inputs_[input_count_++] = recipe;
        for (std::size_t i = 0; i < recipe.size(); ++i) {
          owners_.claim(recipe.name(i), this);
        }
      }
      break;
    }
    case rtde::kStart: {
      const bool ok = !outputs_.empty();
      streaming_ = ok;
      // The first package goes out in this cycle (the phase reaches 1 below), the next one a
      // whole interval later.
      send_phase_ = 1.0 - rate_hz_ / max_rate_hz_;
      reply(rtde::write_accepted(scratch_, rtde::kStart, ok));
      break;
    }
    case rtde::kPause:
      streaming_ = false;
      reply(rtde::write_accepted(scratch_, rtde::kPause, true));
      break;
    case rtde::kDataPackage: {
      const auto p = rtde::parse_data_package(f.payload, true);
      if (!p || p->recipe_id == 0 || p->recipe_id > input_count_) {
        reply(rtde::write_text_message(scratch_, protocol_,
                                       "RTDE input package with an unknown recipe id", "RTDE", 1));
        break;
      }
      const auto& r = inputs_[p->recipe_id - 1];
      if (p->values.size() != r.payload_bytes()) {
        reply(rtde::write_text_message(scratch_, protocol_, "RTDE input package of the wrong size",
                                       "RTDE", 1));
        break;
      }
      apply_inputs(r, p->values);
      break;
    }
    default:
      reply(rtde::write_text_message(scratch_, protocol_, "unknown RTDE package type", "RTDE", 1));
      break;
  }
}

void RtdeServer::apply_inputs(const ur::RtdeRecipe& r, std::span<const std::byte> values) {
  ++io_.input_packages;
  for (std::size_t i = 0; i < r.size(); ++i) {
    const auto& f = r.field(i);
    const auto base = ur::rtde_entry_name(f.entry);
    const std::size_t off = r.offset(i);
    if (base == "input_int_register_") {
      io_.input_int[f.index] = rtde::read_int32(values, off);
    } else if (base == "input_double_register_") {
      io_.input_double[f.index] = rtde::read_double(values, off);
    } else if (base == "input_bit_register_") {
      io_.input_bit[f.index] = rtde::read_uint8(values, off) != 0;
    } else if (base == "standard_digital_output" || base == "configurable_digital_output" ||
               base == "tool_digital_output") {
      // The outputs whose mask bit is set take the value's bit (no mask field: all of them).
      const int shift = base == "standard_digital_output" ? 0 : base[0] == 'c' ? 8 : 16;
      const std::uint64_t width = base[0] == 't' ? 0x3U : 0xFFU;
      const auto mask_at = r.find(std::string(base) + "_mask");
      const std::uint64_t mask =
          (mask_at ? rtde::read_uint8(values, r.offset(*mask_at)) : 0xFFU) & width;
      const std::uint64_t value = rtde::read_uint8(values, off) & width;
      io_.digital_output_bits =
          (io_.digital_output_bits & ~(mask << shift)) | ((value & mask) << shift);
    } else if (base == "speed_slider_fraction") {
      const auto mask = r.find("speed_slider_mask");
      if (!mask || (rtde::read_uint32(values, r.offset(*mask)) & 1U) != 0) {
        io_.speed_slider_fraction = std::clamp(rtde::read_double(values, off), 0.0, 1.0);
      }
    }
  }
}

void RtdeServer::write_value(ur::BeWriter& w, const ur::RtdeFieldRef& f) {
  const auto base = ur::rtde_entry_name(f.entry);
  auto vec6 = [&](const Joints& v) {
    for (double x : v) {
      w.f64(x);
    }
  };
  if (base == "timestamp") {
    w.f64(io_.timestamp_s);
  } else if (base == "actual_q") {
    vec6(io_.q_rad);
  } else if (base == "actual_qd") {
    vec6(io_.qd_rad_s);
  } else if (base == "target_q") {
    vec6(io_.target_q_rad);
  } else if (base == "target_qd") {
    vec6(io_.target_qd_rad_s);
  } else if (base == "actual_TCP_pose" || base == "target_TCP_pose") {
    vec6(io_.tcp_pose);
  } else if (base == "robot_mode") {
    w.i32(io_.robot_mode);
  } else if (base == "safety_mode" || base == "safety_status") {
    w.i32(io_.safety_mode);
  } else if (base == "runtime_state") {
    w.u32(static_cast<std::uint32_t>(io_.runtime_state));
  } else if (base == "speed_scaling") {
    w.f64(io_.speed_scaling);
  } else if (base == "target_speed_fraction") {
    w.f64(io_.speed_slider_fraction);
  } else if (base == "control_step") {
    w.u64(io_.cycle);
  } else if (base == "output_int_register_") {
    w.i32(io_.output_int[f.index]);
  } else if (base == "output_double_register_") {
    w.f64(io_.output_double[f.index]);
  } else if (base == "output_bit_register_") {
    w.u8(io_.output_bit[f.index] ? 1 : 0);
  } else if (base == "input_int_register_") {
    w.i32(io_.input_int[f.index]);
  } else if (base == "input_double_register_") {
    w.f64(io_.input_double[f.index]);
  } else if (base == "input_bit_register_") {
    w.u8(io_.input_bit[f.index] ? 1 : 0);
  } else if (base == "tcp_offset") {
    vec6(io_.tcp_offset);
  } else if (base == "payload") {
    w.f64(io_.payload_kg);
  } else if (base == "payload_cog") {
    for (double x : io_.payload_cog_m) {
      w.f64(x);
    }
  } else if (base == "actual_digital_output_bits") {
    w.u64(io_.digital_output_bits);
  } else if (base == "robot_status_bits") {
    // bit 0 power on, bit 1 program running
    w.u32((io_.robot_mode >= 5 ? 1U : 0U) | (io_.program_running ? 2U : 0U));
  } else if (base == "actual_main_voltage" || base == "actual_robot_voltage") {
    w.f64(48.0);
  } else if (base == "joint_temperatures") {
    vec6({30.0, 30.0, 30.0, 30.0, 30.0, 30.0});
  } else {
    // Every other field: zero of its official type (the size is what clients rely on).
    for (std::size_t i = 0; i < ur::rtde_type_size(f.type); ++i) {
      w.u8(0);
    }
  }
}

void RtdeServer::send_outputs() {
  std::array<std::byte, rtde::kMaxFrameBytes> values{};
  ur::BeWriter w(values);
  for (std::size_t i = 0; i < outputs_.size(); ++i) {
    write_value(w, outputs_.field(i));
  }
  if (!w.ok()) {
    return;
  }
  const std::size_t n =
      rtde::write_data_package(scratch_, protocol_ >= 2, outputs_.id, w.written());
  if (n > 0 && tx_.append(std::span<const std::byte>(scratch_).first(n))) {
    ++sent_;
  }
}

}  // namespace labmm::drivers::sim
