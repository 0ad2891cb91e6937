// Seeded mutation fuzzing: valid messages of every interface are mutated (bit flips, byte
// overwrites with boundary values, insertions, deletions, truncation, splices) and fed to each
// parser, stateless and stateful. Pass = no crash, no sanitizer report, invariants hold: views
// inside their input, values within their types' ranges, writers and parsers agreeing, peers'
// output well formed, counters consistent (each test says which). CI draws the seed per run.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "labmm/core/runtime/hal/memory_byte_stream.hpp"
#include "labmm/drivers/sim/ur_emulator/external_control_params.hpp"
#include "labmm/drivers/sim/ur_emulator/memory_link.hpp"
#include "labmm/drivers/sim/ur_emulator/script_sink.hpp"
#include "labmm/drivers/sim/ur_emulator/ur_emulator.hpp"
#include "labmm/drivers/ur/control_codec.hpp"
#include "labmm/drivers/ur/dashboard_client.hpp"
#include "labmm/drivers/ur/external_control_script.hpp"
#include "labmm/drivers/ur/primary_client.hpp"
#include "labmm/drivers/ur/primary_codec.hpp"
#include "labmm/drivers/ur/rtde_client.hpp"
#include "labmm/drivers/ur/rtde_codec.hpp"
#include "labmm/test/test_options.hpp"

namespace {
namespace rtde = labmm::drivers::ur::rtde;
namespace primary = labmm::drivers::ur::primary;
namespace control = labmm::drivers::ur::control;
using Bytes = std::vector<std::byte>;

// splitmix64: explicit, seeded, the same on every standard library.
struct Rng {
  std::uint64_t s;
  std::uint64_t next() {
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  std::size_t below(std::size_t n) { return n == 0 ? 0 : static_cast<std::size_t>(next() % n); }
};

Bytes mutate(const std::vector<Bytes>& seeds, Rng& rng) {
  Bytes b = seeds[rng.below(seeds.size())];
  const std::size_t rounds = 1 + rng.below(4);
  static constexpr std::array<std::uint8_t, 8> kMagic{0x00, 0x01, 0x02, 0x03,
                                                      0x7F, 0x80, 0xFE, 0xFF};
  for (std::size_t r = 0; r < rounds; ++r) {
    switch (rng.below(7)) {
      case 0:
        if (!b.empty()) {
          b[rng.below(b.size())] ^= static_cast<std::byte>(1U << rng.below(8));
        }
        break;
      case 1:
        if (!b.empty()) {
          b[rng.below(b.size())] = static_cast<std::byte>(kMagic[rng.below(kMagic.size())]);
        }
        break;
      case 2:
        b.insert(b.begin() + static_cast<std::ptrdiff_t>(rng.below(b.size() + 1)),
                 static_cast<std::byte>(rng.next()));
        break;
      case 3:
        if (!b.empty()) {
          b.erase(b.begin() + static_cast<std::ptrdiff_t>(rng.below(b.size())));
        }
        break;
      case 4:
        b.resize(rng.below(b.size() + 1));
        break;
      case 5: {
        const Bytes& o = seeds[rng.below(seeds.size())];
        b.insert(b.end(), o.begin(), o.end());
        break;
      }
      default:
        if (b.size() >= 2) {  // a size/length field: big-endian boundary values
          const std::size_t at = rng.below(b.size() - 1);
          b[at] = static_cast<std::byte>(kMagic[rng.below(kMagic.size())]);
          b[at + 1] = static_cast<std::byte>(kMagic[rng.below(kMagic.size())]);
        }
        break;
    }
  }
  return b;
}

Bytes of(std::span<const std::byte> s) {
  return Bytes(s.begin(), s.end());
}

// A view a parser returns lies inside the buffer it parsed (no pointer past the input).
bool inside(std::span<const std::byte> outer, const void* data, std::size_t size) {
  const auto* b = reinterpret_cast<const std::byte*>(data);
  return size == 0 || (b >= outer.data() && b + size <= outer.data() + outer.size());
}
bool inside(std::span<const std::byte> outer, std::string_view v) {
  return inside(outer, v.data(), v.size());
}
bool inside(std::span<const std::byte> outer, std::span<const std::byte> v) {
  return inside(outer, v.data(), v.size());
}

// What a peer wrote, in the pieces it came in, as frames of one interface: every complete frame
// must be well formed (`next` returns kFrame or kNeedMore, never kInvalid) and of a type the
// writer may send. reset() at a reconnection.
template <typename FrameView, typename Result>
struct FrameStream {
  Result (*next)(std::span<const std::byte>, FrameView&, std::size_t&);
  Bytes pending;
  std::uint64_t frames = 0;
  std::uint64_t invalid = 0;
  std::uint64_t bytes = 0;
  template <typename TypeOk>
  void feed(std::span<const std::byte> in, TypeOk type_ok) {
    bytes += in.size();
    pending.insert(pending.end(), in.begin(), in.end());
    std::span<const std::byte> rest(pending);
    for (;;) {
      FrameView f;
      std::size_t used = 0;
      const Result r = next(rest, f, used);
      if (r == Result::kNeedMore) break;
      if (r != Result::kFrame || !type_ok(f.type)) {
        ++invalid;
        rest = {};
        break;
      }
      ++frames;
      rest = rest.subspan(used);
    }
    pending.erase(pending.begin(), pending.end() - static_cast<std::ptrdiff_t>(rest.size()));
  }
  void reset() { pending.clear(); }
};
using RtdeStream = FrameStream<rtde::FrameView, rtde::FrameResult>;
using PrimaryStream = FrameStream<primary::FrameView, primary::FrameResult>;

// The RTDE types a client sends, and those a controller sends.
bool client_rtde_type(std::uint8_t t) {
  return t == rtde::kRequestProtocolVersion || t == rtde::kGetUrcontrolVersion ||
         t == rtde::kSetupOutputs || t == rtde::kSetupInputs || t == rtde::kStart ||
         t == rtde::kPause || t == rtde::kDataPackage;
}
bool controller_rtde_type(std::uint8_t t) {
  return client_rtde_type(t) || t == rtde::kTextMessage;
}
template <typename Fn>
Bytes make(Fn&& fn) {
  std::array<std::byte, 8192> buf{};
  const std::size_t n = fn(std::span<std::byte>(buf));
  return Bytes(buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(n));
}

std::vector<Bytes> rtde_seeds() {
  std::array<std::byte, 64> values{};
  return {
      make([](auto b) { return rtde::write_request_protocol_version(b, 2); }),
      make([](auto b) { return rtde::write_accepted(b, rtde::kRequestProtocolVersion, true); }),
      make([](auto b) {
        return rtde::write_urcontrol_version(b, {5, 15, 0, 1});
      }),
      make([](auto b) {
        return rtde::write_setup_outputs(b, 2, 500.0, "timestamp,actual_q,robot_mode");
      }),
      make([](auto b) {
        return rtde::write_setup_reply(b, rtde::kSetupOutputs, true, 1, "DOUBLE,VECTOR6D,INT32");
      }),
      make([](auto b) {
        return rtde::write_setup_inputs(b, "speed_slider_mask,speed_slider_fraction");
      }),
      make([](auto b) {
        return rtde::write_setup_reply(b, rtde::kSetupInputs, true, 1, "UINT32,DOUBLE");
      }),
      make([](auto b) { return rtde::write_start(b); }),
      make([](auto b) { return rtde::write_accepted(b, rtde::kStart, true); }),
      make([&](auto b) {
        return rtde::write_data_package(b, true, 1, std::span<const std::byte>(values).first(60));
      }),
      make([](auto b) { return rtde::write_text_message(b, 2, "warning", "RTDE", 1); }),
  };
}

std::size_t cases() {
  return labmm::test::case_count(20000);
}

TEST(UrFuzz, RtdeFramesAndPayloads) {
  Rng rng{labmm::test::seed()};
  const auto seeds = rtde_seeds();
  std::uint64_t frames = 0;
  for (std::size_t c = 0; c < cases(); ++c) {
    const Bytes in = mutate(seeds, rng);
    std::span<const std::byte> rest(in);
    while (true) {
      rtde::FrameView f;
      std::size_t used = 0;
      if (rtde::next_frame(rest, f, used) != rtde::FrameResult::kFrame) {
        break;
      }
      ASSERT_GE(used, rtde::kHeaderBytes);
      ASSERT_LE(used, rest.size());
      ASSERT_LE(used, rtde::kMaxFrameBytes);
      ASSERT_EQ(f.payload.size(), used - rtde::kHeaderBytes);
      ASSERT_TRUE(inside(rest.first(used), f.payload));
      ++frames;
      for (std::uint16_t p : {1, 2}) {
        (void)rtde::parse_protocol_version_request(f.payload);
        (void)rtde::parse_accepted(f.payload);
        (void)rtde::parse_urcontrol_version(f.payload);
        if (auto o = rtde::parse_setup_outputs_request(f.payload, p)) {
          ASSERT_TRUE(inside(f.payload, o->names));
          if (p == 1) {
            ASSERT_EQ(o->frequency_hz, 0.0);
          }
        }
        if (auto r = rtde::parse_setup_reply(f.payload, p == 2)) {
          ASSERT_TRUE(inside(f.payload, r->types));
          if (p == 1) {
            ASSERT_EQ(r->recipe_id, 0);
          }
        }
        if (auto m = rtde::parse_text_message(f.payload, p)) {
          ASSERT_TRUE(inside(f.payload, m->message));
          ASSERT_TRUE(inside(f.payload, m->source));
        }
        if (auto d = rtde::parse_data_package(f.payload, p == 2)) {
          ASSERT_TRUE(inside(f.payload, d->values));
          for (std::size_t off = 0; off < 70; off += 7) {
            (void)rtde::read_vector6d(d->values, off);
            (void)rtde::read_uint64(d->values, off);
          }
        }
      }
      rest = rest.subspan(used);
    }
  }
  EXPECT_GT(frames, cases() / 4);  // the mutations still reach the payload parsers
}

TEST(UrFuzz, PrimaryPackages) {
  Rng rng{labmm::test::seed() + 1};
  primary::ConfigurationData cfg;
  primary::KinematicsInfo kin;
  primary::RobotModeData mode;
  const std::vector<Bytes> seeds{
      make([&](auto b) { return primary::write_robot_state(b, mode, &cfg, &kin); }),
      make([&](auto b) { return primary::write_robot_state(b, mode, nullptr, nullptr); }),
      make([](auto b) {
        return primary::write_version(b, 1, {"URControl", 5, 15, 0, 1, "date"});
      }),
      make([](auto b) {
        return primary::write_key(b, 1, {0, 0, "PROGRAM_XXX_STARTED", "externalControl"});
      }),
      make([](auto b) {
        return primary::write_error_code(b, 1, {1, 2, 3, 4, 5, "x"});
      }),
      make([](auto b) {
        return primary::write_runtime_exception(b, 1, {1, 2, "boom"});
      }),
  };
  std::uint64_t states = 0;
  std::uint64_t round_trips = 0;
  std::uint64_t messages = 0;
  // A robot state re-written from what was parsed parses to the same values: written again, it
  // gives the same bytes (compared as bytes, so a NaN field compares too).
  const auto rewrite = [](const primary::RobotState& s) {
    return make([&](auto b) {
      return primary::write_robot_state(b, s.mode, s.has_config ? &s.config : nullptr,
                                        s.has_kinematics ? &s.kinematics : nullptr);
    });
  };
  for (std::size_t c = 0; c < cases(); ++c) {
    const Bytes in = mutate(seeds, rng);
    std::span<const std::byte> rest(in);
    while (true) {
      primary::FrameView f;
      std::size_t used = 0;
      if (primary::next_frame(rest, f, used) != primary::FrameResult::kFrame) {
        break;
      }
      ASSERT_LE(used, rest.size());
      ASSERT_LE(used, primary::kMaxFrameBytes);
      ASSERT_TRUE(inside(rest.first(used), f.payload));
      primary::RobotState s;
      if (primary::parse_robot_state(f.payload, s)) {
        ++states;
        if (s.has_mode) {
          const Bytes once = rewrite(s);
          primary::FrameView g;
          std::size_t g_used = 0;
          ASSERT_EQ(primary::next_frame(once, g, g_used), primary::FrameResult::kFrame);
          primary::RobotState again;
          ASSERT_TRUE(primary::parse_robot_state(g.payload, again));
          ASSERT_EQ(again.has_config, s.has_config);
          ASSERT_EQ(again.has_kinematics, s.has_kinematics);
          ASSERT_EQ(rewrite(again), once) << "case " << c;
          ++round_trips;
        }
      }
      if (auto m = primary::parse_robot_message(f.payload)) {
        ASSERT_TRUE(inside(f.payload, m->body));
        ++messages;
        if (auto v = primary::parse_version(m->body)) {
          ASSERT_TRUE(inside(m->body, v->project_name));
          ASSERT_TRUE(inside(m->body, v->build_date));
        }
        if (auto k = primary::parse_key(m->body)) {
          ASSERT_TRUE(inside(m->body, k->title));
          ASSERT_TRUE(inside(m->body, k->text));
        }
        if (auto e = primary::parse_error_code(m->body)) {
          ASSERT_TRUE(inside(m->body, e->text));
        }
        if (auto x = primary::parse_runtime_exception(m->body)) {
          ASSERT_TRUE(inside(m->body, x->text));
        }
      }
      rest = rest.subspan(used);
    }
  }
  std::printf("primary: %llu robot states (%llu re-written and re-parsed), %llu messages\n",
              static_cast<unsigned long long>(states), static_cast<unsigned long long>(round_trips),
              static_cast<unsigned long long>(messages));
  EXPECT_GT(round_trips, cases() / 100);
  EXPECT_GT(messages, cases() / 100);
}

TEST(UrFuzz, ControlMessages) {
  Rng rng{labmm::test::seed() + 2};
  const std::vector<Bytes> seeds{
      make([](auto b) {
        return control::write_reverse(b, {20, {1, 2, 3, 4, 5, 6}, control::ControlMode::kServoj});
      }),
      make([](auto b) { return control::write_trajectory_point(b, {}); }),
      make([](auto b) { return control::write_script_command(b, {}); }),
      make([](auto b) { return control::write_result(b, 0); }),
  };
  // Every message is fixed-size int32s: a parsed one is in range (the mode and command the
  // enums know, values within int32 / 1e6) and writes back to exactly the bytes it came from.
  constexpr double kMaxScaled = 2147483648.0 / control::kMultJointState;
  std::uint64_t ok = 0;
  for (std::size_t c = 0; c < cases(); ++c) {
    const Bytes in = mutate(seeds, rng);
    if (auto m = control::parse_reverse(in)) {
      ++ok;
      const auto mode = static_cast<std::int32_t>(m->mode);
      ASSERT_TRUE(mode >= -2 && mode <= 8) << mode;
      const bool plain =
          m->mode == control::ControlMode::kForward || m->mode == control::ControlMode::kFreedrive;
      for (double v : m->values) ASSERT_LE(std::abs(v), plain ? 2147483648.0 : kMaxScaled);
      ASSERT_EQ(make([&](auto b) { return control::write_reverse(b, *m); }), in);
    }
    if (auto p = control::parse_trajectory_point(in)) {
      ++ok;
      ASSERT_LE(std::abs(p->duration_s), 2147483648.0 / control::kMultTime);
      ASSERT_EQ(make([&](auto b) { return control::write_trajectory_point(b, *p); }), in);
    }
    if (auto k = control::parse_script_command(in)) {
      ++ok;
      ASSERT_TRUE(k->command >= 0 && k->command <= 12) << k->command;
      for (double v : k->args) ASSERT_LE(std::abs(v), kMaxScaled);
      ASSERT_EQ(make([&](auto b) { return control::write_script_command(b, *k); }), in);
    }
    if (auto r = control::parse_result(in)) {
      ++ok;
      ASSERT_EQ(make([&](auto b) { return control::write_result(b, *r); }), in);
    }
  }
  std::printf("control: %llu messages parsed, each in range and written back to its bytes\n",
              static_cast<unsigned long long>(ok));
  EXPECT_GT(ok, cases() / 20);
}

TEST(UrFuzz, ScriptTextAndExternalControlRecognition) {
  Rng rng{labmm::test::seed() + 3};
  const std::string prog = labmm::drivers::ur::headless_upload({});
  const std::vector<Bytes> seeds{
      of(labmm::drivers::ur::as_bytes(prog)),
      of(labmm::drivers::ur::as_bytes("power on\nset robotmode run\n")),
      of(labmm::drivers::ur::as_bytes("def p():\n  if x:\n  end\nend\n"))};
  // A recognised external-control program names three ports in 1..65535, a host and a step time
  // that occur in its text (within (0, 1) s); a command or program the assembler hands on is no
  // longer than what was fed since its last reset, and a command is one line.
  struct Sink : labmm::drivers::sim::ScriptSink {
    std::size_t commands = 0;
    std::size_t programs = 0;
    std::size_t recognised = 0;
    std::size_t fed = 0;
    std::size_t violations = 0;
    void check(std::string_view text) {
      const auto p = labmm::drivers::sim::parse_external_control(text);
      if (!p) return;
      ++recognised;
      const bool ok = p->reverse_port != 0 && p->trajectory_port != 0 &&
                      p->script_command_port != 0 && text.find(p->host) != std::string_view::npos &&
                      p->steptime_s > 0.0 && p->steptime_s < 1.0;
      violations += ok ? 0 : 1;
    }
    void on_script_command(std::string_view line) override {
      ++commands;
      violations += (line.size() > fed || line.find('\n') != std::string_view::npos) ? 1 : 0;
    }
    void on_program(std::string, std::string text) override {
      ++programs;
      violations += text.size() > fed ? 1 : 0;
      check(text);
    }
  } sink;
  labmm::drivers::sim::ScriptAssembler a(sink);
  const std::size_t n = cases();
  for (std::size_t c = 0; c < n; ++c) {
    const Bytes in = mutate(seeds, rng);
    const std::string_view text(reinterpret_cast<const char*>(in.data()), in.size());
    sink.fed += in.size();
    a.feed(text);
    sink.check(text);
    if (c % 16 == 0) {
      a.reset();
      sink.fed = 0;
    }
  }
  std::printf("script: %zu commands, %zu programs, %zu recognised as external control\n",
              sink.commands, sink.programs, sink.recognised);
  EXPECT_EQ(sink.violations, 0U);
  EXPECT_GT(sink.commands, 0U);
  EXPECT_GT(sink.recognised, n / 100);
}

// The stateful parsers: the driver's clients and the emulator's servers fed mutated streams.
TEST(UrFuzz, DriverClientsOnMutatedStreams) {
  Rng rng{labmm::test::seed() + 4};
  auto seeds = rtde_seeds();
  primary::ConfigurationData cfg;
  primary::KinematicsInfo kin;
  primary::RobotModeData mode;
  const std::vector<Bytes> pseeds{
      make([&](auto b) { return primary::write_robot_state(b, mode, &cfg, &kin); }),
      make([](auto b) {
        return primary::write_version(b, 1, {"URControl", 5, 15, 0, 1, "d"});
      })};
  const std::vector<Bytes> dseeds{
      of(labmm::drivers::ur::as_bytes("Connected: Universal Robots Dashboard Server\n")),
      of(labmm::drivers::ur::as_bytes("Powering on\n"))};
  labmm::core::runtime::MemoryChannel r(1 << 16);
  labmm::core::runtime::MemoryChannel p(1 << 16);
  labmm::core::runtime::MemoryChannel d(1 << 12);
  labmm::drivers::ur::RtdeClient rc(r.client(), {});
  labmm::drivers::ur::PrimaryClient pc(p.client());
  labmm::drivers::ur::DashboardClient dc(d.client());
  std::array<std::byte, 1 << 14> sink{};
  const std::size_t n = cases();
  std::int64_t t = 0;
  // Whatever the controller sends, the clients stay consistent: the RTDE client writes only
  // well-formed frames of the types a client sends; the primary and dashboard clients, asked
  // nothing, write nothing; counters never run backwards; protocol is 1 or 2; a stream the
  // client counts as skipped was a package it counted.
  RtdeStream sent{rtde::next_frame, {}, 0, 0, 0};
  std::uint64_t other_bytes = 0;
  std::uint64_t last_packages = 0;
  std::uint64_t streamed = 0;
  std::uint64_t inconsistent = 0;
  const auto drain = [&] {
    for (;;) {
      const auto got = r.server().read_some(sink).bytes;
      if (got == 0) break;
      sent.feed(std::span<const std::byte>(sink).first(got), client_rtde_type);
    }
    for (auto* ch : {&p, &d}) {
      for (;;) {
        const auto got = ch->server().read_some(sink).bytes;
        if (got == 0) break;
        other_bytes += got;
      }
    }
  };
  const auto check = [&] {
    if (rc.protocol() != 1 && rc.protocol() != 2) ++inconsistent;
    if (rc.packages() < last_packages || rc.skipped() > rc.packages()) ++inconsistent;
    if (pc.failed() && pc.connected()) ++inconsistent;
    if (dc.ready() && !dc.connected()) ++inconsistent;
    last_packages = rc.packages();
    streamed += rc.streaming() ? 1 : 0;
  };
  for (std::size_t c = 0; c < n; ++c) {
    if (c % 32 == 0) {
      drain();
      for (auto* ch : {&r, &p, &d}) {
        ch->server().close();
        ch->server().open_step();
      }
      sent.reset();
      rc.start(t);
      pc.start(t);
      dc.start();
      last_packages = rc.packages();
    }
    for (auto* ch : {&r, &p, &d}) {
      ch->server().open_step();
    }
    rc.step(t);
    pc.step(t);
    dc.step(t);
    const Bytes a = mutate(seeds, rng);
    const Bytes b = mutate(pseeds, rng);
    const Bytes e = mutate(dseeds, rng);
    r.server().write_some(a);
    p.server().write_some(b);
    d.server().write_some(e);
    drain();
    check();
    t += 2'000'000;
    rc.step(t);
    pc.step(t);
    dc.step(t);
    check();
  }
  drain();
  std::printf("driver clients: %llu RTDE frames sent (%llu bytes), %llu steps streaming\n",
              static_cast<unsigned long long>(sent.frames),
              static_cast<unsigned long long>(sent.bytes),
              static_cast<unsigned long long>(streamed));
  EXPECT_EQ(sent.invalid, 0U) << "the RTDE client wrote a malformed frame";
  EXPECT_EQ(other_bytes, 0U) << "the primary or dashboard client wrote unasked";
  EXPECT_EQ(inconsistent, 0U);
  EXPECT_GT(sent.frames, n / 32);  // every restart sends at least the protocol request
}

TEST(UrFuzz, EmulatorServersOnMutatedStreams) {
  Rng rng{labmm::test::seed() + 5};
  const auto seeds = rtde_seeds();
  const std::vector<Bytes> dseeds{
      of(labmm::drivers::ur::as_bytes("robotmode\npower on\nplay\n")),
      of(labmm::drivers::ur::as_bytes("load a.urp\nprogramState\nquit\n"))};
  const std::vector<Bytes> sseeds{
      of(labmm::drivers::ur::as_bytes(labmm::drivers::ur::headless_upload({}))),
      of(labmm::drivers::ur::as_bytes("power on\nset robotmode run\nstop program\n"))};
  labmm::drivers::sim::MemoryLink link;
  labmm::drivers::sim::UrEmulatorConfig cfg;
  cfg.start_running = true;
  labmm::drivers::sim::UrEmulator emu(cfg, link.emulator_streams());
  std::array<std::byte, 1 << 16> sink{};
  const std::size_t n = cases();
  std::int64_t t = 0;
  // Whatever a client sends, the emulator answers only in well-formed frames (RTDE of the
  // controller's types; primary) and in dashboard lines no longer than a reply can be.
  RtdeStream rtde_out{rtde::next_frame, {}, 0, 0, 0};
  PrimaryStream primary_out{primary::next_frame, {}, 0, 0, 0};
  constexpr std::size_t kLongestReplyBytes = 1024;
  std::size_t line_bytes = 0;
  std::uint64_t lines = 0;
  std::uint64_t long_lines = 0;
  const auto any_type = [](std::uint8_t) { return true; };
  for (std::size_t c = 0; c < n; ++c) {
    emu.step(t);
    for (auto* ch : {&link.rtde, &link.dashboard, &link.primary}) {
      ch->client().open_step();
    }
    link.rtde.client().write_some(mutate(seeds, rng));
    link.dashboard.client().write_some(mutate(dseeds, rng));
    if (c % 8 == 0) {
      link.primary.client().write_some(mutate(sseeds, rng));
    }
    t += 2'000'000;
    emu.step(t);
    for (auto* ch : {&link.rtde, &link.dashboard, &link.primary}) {
      for (;;) {
        const auto got = ch->client().read_some(sink).bytes;
        if (got == 0) break;
        const auto piece = std::span<const std::byte>(sink).first(got);
        if (ch == &link.rtde) rtde_out.feed(piece, controller_rtde_type);
        if (ch == &link.primary) primary_out.feed(piece, any_type);
        if (ch == &link.dashboard) {
          for (const std::byte b : piece) {
            if (b == std::byte{'\n'}) {
              ++lines;
              line_bytes = 0;
            } else if (++line_bytes == kLongestReplyBytes + 1) {
              ++long_lines;
            }
          }
        }
      }
      if (!ch->client().is_open() || c % 64 == 0) {
        ch->client().close();
        if (ch == &link.rtde) rtde_out.reset();
        if (ch == &link.primary) primary_out.reset();
        if (ch == &link.dashboard) line_bytes = 0;
      }
    }
  }
  std::printf("emulator: %llu RTDE frames, %llu primary frames, %llu dashboard lines out\n",
              static_cast<unsigned long long>(rtde_out.frames),
              static_cast<unsigned long long>(primary_out.frames),
              static_cast<unsigned long long>(lines));
  EXPECT_GT(emu.cycles(), n);
  EXPECT_EQ(rtde_out.invalid, 0U) << "the emulator wrote a malformed RTDE frame";
  EXPECT_EQ(primary_out.invalid, 0U) << "the emulator wrote a malformed primary frame";
  EXPECT_EQ(long_lines, 0U) << "a dashboard reply longer than " << kLongestReplyBytes << " bytes";
  EXPECT_GT(rtde_out.frames, 0U);
  EXPECT_GT(primary_out.frames, 0U);
  EXPECT_GT(lines, 0U);
}

}  // namespace
