// Seeded mutation fuzzing: valid messages of every interface are mutated (bit flips, byte
// overwrites with boundary values, insertions, deletions, truncation, splices) and fed to each
// parser, stateless and stateful. Pass = no crash, no sanitizer report, invariants hold.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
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
      ++frames;
      for (std::uint16_t p : {1, 2}) {
        (void)rtde::parse_protocol_version_request(f.payload);
        (void)rtde::parse_accepted(f.payload);
        (void)rtde::parse_urcontrol_version(f.payload);
        (void)rtde::parse_setup_outputs_request(f.payload, p);
        (void)rtde::parse_setup_reply(f.payload, p == 2);
        (void)rtde::parse_text_message(f.payload, p);
        if (auto d = rtde::parse_data_package(f.payload, p == 2)) {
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
      primary::RobotState s;
      states += primary::parse_robot_state(f.payload, s) ? 1 : 0;
      if (auto m = primary::parse_robot_message(f.payload)) {
        (void)primary::parse_version(m->body);
        (void)primary::parse_key(m->body);
        (void)primary::parse_error_code(m->body);
        (void)primary::parse_runtime_exception(m->body);
      }
      rest = rest.subspan(used);
    }
  }
  EXPECT_GT(states, 0U);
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
  std::uint64_t ok = 0;
  for (std::size_t c = 0; c < cases(); ++c) {
    const Bytes in = mutate(seeds, rng);
    ok += control::parse_reverse(in) ? 1 : 0;
    ok += control::parse_trajectory_point(in) ? 1 : 0;
    ok += control::parse_script_command(in) ? 1 : 0;
    ok += control::parse_result(in) ? 1 : 0;
  }
  EXPECT_GT(ok, 0U);
}

TEST(UrFuzz, ScriptTextAndExternalControlRecognition) {
  Rng rng{labmm::test::seed() + 3};
  const std::string prog = labmm::drivers::ur::headless_upload({});
  const std::vector<Bytes> seeds{
      of(labmm::drivers::ur::as_bytes(prog)),
      of(labmm::drivers::ur::as_bytes("power on\nset robotmode run\n")),
      of(labmm::drivers::ur::as_bytes("def p():\n  if x:\n  end\nend\n"))};
  struct Sink : labmm::drivers::sim::ScriptSink {
    std::size_t n = 0;
    void on_script_command(std::string_view) override { ++n; }
    void on_program(std::string, std::string text) override {
      n += labmm::drivers::sim::parse_external_control(text) ? 1 : 0;
    }
  } sink;
  labmm::drivers::sim::ScriptAssembler a(sink);
  const std::size_t n = cases();
  for (std::size_t c = 0; c < n; ++c) {
    const Bytes in = mutate(seeds, rng);
    a.feed(std::string_view(reinterpret_cast<const char*>(in.data()), in.size()));
    (void)labmm::drivers::sim::parse_external_control(
        std::string_view(reinterpret_cast<const char*>(in.data()), in.size()));
    if (c % 16 == 0) {
      a.reset();
    }
  }
  EXPECT_GT(sink.n, 0U);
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
  for (std::size_t c = 0; c < n; ++c) {
    if (c % 32 == 0) {
      for (auto* ch : {&r, &p, &d}) {
        ch->server().close();
        ch->server().open_step();
      }
      rc.start(t);
      pc.start(t);
      dc.start();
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
    while (r.server().read_some(sink).bytes > 0) {
    }
    t += 2'000'000;
    rc.step(t);
    pc.step(t);
    dc.step(t);
  }
  SUCCEED();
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
      while (ch->client().read_some(sink).bytes > 0) {
      }
      if (!ch->client().is_open() || c % 64 == 0) {
        ch->client().close();
      }
    }
  }
  EXPECT_GT(emu.cycles(), n);
}

}  // namespace
