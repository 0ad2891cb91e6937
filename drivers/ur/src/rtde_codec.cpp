#include "labmm/drivers/ur/rtde_codec.hpp"

#include "labmm/drivers/ur/wire.hpp"

namespace labmm::drivers::ur::rtde {
namespace {

// Writes header + body(w) and patches the size; 0 when it does not fit.
template <typename Body>
std::size_t frame(std::span<std::byte> out, std::uint8_t type, Body&& body) {
  BeWriter w(out);
  w.u16(0);
  w.u8(type);
  body(w);
  if (!w.ok() || w.size() > 0xFFFF) {
    return 0;
  }
  w.patch_u16(0, static_cast<std::uint16_t>(w.size()));
  return w.size();
}

}  // namespace

FrameResult next_frame(std::span<const std::byte> buf, FrameView& f, std::size_t& consumed) {
  consumed = 0;
  if (buf.size() < kHeaderBytes) {
    return FrameResult::kNeedMore;
  }
  BeReader r(buf);
  const std::size_t size = r.u16();
  const std::uint8_t type = r.u8();
  if (size < kHeaderBytes || size > kMaxFrameBytes) {
    return FrameResult::kInvalid;
  }
  if (buf.size() < size) {
    return FrameResult::kNeedMore;
  }
  f.type = type;
  f.payload = buf.subspan(kHeaderBytes, size - kHeaderBytes);
  consumed = size;
  return FrameResult::kFrame;
}

std::size_t write_request_protocol_version(std::span<std::byte> out, std::uint16_t version) {
  return frame(out, kRequestProtocolVersion, [&](BeWriter& w) { w.u16(version); });
}
std::size_t write_get_urcontrol_version(std::span<std::byte> out) {
  return frame(out, kGetUrcontrolVersion, [](BeWriter&) {});
}
std::size_t write_setup_outputs(std::span<std::byte> out, std::uint16_t protocol,
                                double frequency_hz, std::string_view names_csv) {
  return frame(out, kSetupOutputs, [&](BeWriter& w) {
    if (protocol >= 2) {
      w.f64(frequency_hz);
    }
    w.text(names_csv);
  });
}
std::size_t write_setup_inputs(std::span<std::byte> out, std::string_view names_csv) {
  return frame(out, kSetupInputs, [&](BeWriter& w) { w.text(names_csv); });
}
std::size_t write_start(std::span<std::byte> out) {
  return frame(out, kStart, [](BeWriter&) {});
}
std::size_t write_pause(std::span<std::byte> out) {
  return frame(out, kPause, [](BeWriter&) {});
}
std::size_t write_data_package(std::span<std::byte> out, bool with_id, std::uint8_t recipe_id,
                               std::span<const std::byte> values) {
  return frame(out, kDataPackage, [&](BeWriter& w) {
    if (with_id) {
      w.u8(recipe_id);
    }
    w.text(std::string_view(reinterpret_cast<const char*>(values.data()), values.size()));
  });
}

std::size_t write_accepted(std::span<std::byte> out, std::uint8_t type, bool accepted) {
  return frame(out, type, [&](BeWriter& w) { w.u8(accepted ? 1 : 0); });
}
std::size_t write_urcontrol_version(std::span<std::byte> out, const ControllerVersion& v) {
  return frame(out, kGetUrcontrolVersion, [&](BeWriter& w) {
    w.u32(v.major);
    w.u32(v.minor);
    w.u32(v.bugfix);
    w.u32(v.build);
  });
}
std::size_t write_setup_reply(std::span<std::byte> out, std::uint8_t type, bool with_id,
                              std::uint8_t recipe_id, std::string_view types_csv) {
  return frame(out, type, [&](BeWriter& w) {
    if (with_id) {
      w.u8(recipe_id);
    }
    w.text(types_csv);
  });
}
std::size_t write_text_message(std::span<std::byte> out, std::uint16_t protocol,
                               std::string_view message, std::string_view source,
                               std::uint8_t level) {
  return frame(out, kTextMessage, [&](BeWriter& w) {
    if (protocol >= 2) {
      const auto m = message.substr(0, 255);
      const auto s = source.substr(0, 255);
      w.u8(static_cast<std::uint8_t>(m.size()));
      w.text(m);
      w.u8(static_cast<std::uint8_t>(s.size()));
      w.text(s);
      w.u8(level);
    } else {
      w.u8(level);
      w.text(message);
    }
  });
}

std::optional<std::uint16_t> parse_protocol_version_request(std::span<const std::byte> payload) {
  BeReader r(payload);
  const auto v = r.u16();
  if (!r.ok() || r.remaining() != 0) {
    return std::nullopt;
  }
  return v;
}

std::optional<bool> parse_accepted(std::span<const std::byte> payload) {
  BeReader r(payload);
  const auto v = r.u8();
  if (!r.ok() || r.remaining() != 0) {
    return std::nullopt;
  }
  return v != 0;
}

std::optional<ControllerVersion> parse_urcontrol_version(std::span<const std::byte> payload) {
  BeReader r(payload);
  ControllerVersion v;
  v.major = r.u32();
  v.minor = r.u32();
  v.bugfix = r.u32();
  v.build = r.u32();
  if (!r.ok() || r.remaining() != 0) {
    return std::nullopt;
  }
  return v;
}

std::optional<SetupOutputsRequest> parse_setup_outputs_request(std::span<const std::byte> payload,
                                                               std::uint16_t protocol) {
  BeReader r(payload);
  SetupOutputsRequest req;
  if (protocol >= 2) {
    req.frequency_hz = r.f64();
  }
  req.names = r.rest();
  if (!r.ok()) {
    return std::nullopt;
  }
  return req;
}

std::optional<SetupReply> parse_setup_reply(std::span<const std::byte> payload, bool with_id) {
  BeReader r(payload);
  SetupReply reply;
  if (with_id) {
    reply.recipe_id = r.u8();
  }
  reply.types = r.rest();
  if (!r.ok()) {
    return std::nullopt;
  }
  return reply;
}

std::optional<DataPackage> parse_data_package(std::span<const std::byte> payload, bool with_id) {
  BeReader r(payload);
  DataPackage p;
  if (with_id) {
    p.recipe_id = r.u8();
  }
  if (!r.ok()) {
    return std::nullopt;
  }
  p.values = payload.subspan(r.position());
  return p;
}

std::optional<TextMessage> parse_text_message(std::span<const std::byte> payload,
                                              std::uint16_t protocol) {
  BeReader r(payload);
  TextMessage m;
  if (protocol >= 2) {
    m.message = r.text(r.u8());
    m.source = r.text(r.u8());
    m.level = r.u8();
    if (!r.ok() || r.remaining() != 0) {
      return std::nullopt;
    }
  } else {
    m.level = r.u8();
    m.message = r.rest();
    if (!r.ok()) {
      return std::nullopt;
    }
  }
  return m;
}

namespace {
BeReader at(std::span<const std::byte> values, std::size_t offset) {
  return BeReader(offset <= values.size() ? values.subspan(offset) : std::span<const std::byte>{});
}
}  // namespace

double read_double(std::span<const std::byte> values, std::size_t offset) {
  return at(values, offset).f64();
}
std::int32_t read_int32(std::span<const std::byte> values, std::size_t offset) {
  return at(values, offset).i32();
}
std::uint32_t read_uint32(std::span<const std::byte> values, std::size_t offset) {
  return at(values, offset).u32();
}
std::uint64_t read_uint64(std::span<const std::byte> values, std::size_t offset) {
  return at(values, offset).u64();
}
std::uint8_t read_uint8(std::span<const std::byte> values, std::size_t offset) {
  return at(values, offset).u8();
}
std::array<double, 6> read_vector6d(std::span<const std::byte> values, std::size_t offset) {
  BeReader r = at(values, offset);
  std::array<double, 6> v{};
  for (auto& x : v) {
    x = r.f64();
  }
  return v;
}
std::array<double, 3> read_vector3d(std::span<const std::byte> values, std::size_t offset) {
  BeReader r = at(values, offset);
  std::array<double, 3> v{};
  for (auto& x : v) {
    x = r.f64();
  }
  return v;
}

}  // namespace labmm::drivers::ur::rtde
