// The emulator where a real controller's clients notice it: RTDE's first interval, digital
// outputs, large and malformed setups; the dashboard's commands and its reply buffer; URScript
// statements over several lines; syntax errors reported on the primary port; reading a large
// program in linear time. The scripts here are written for these tests from UR's URScript
// manual (not labmm's program).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "labmm/drivers/sim/ur_emulator/external_control_params.hpp"
#include "labmm/drivers/sim/ur_emulator/memory_link.hpp"
#include "labmm/drivers/sim/ur_emulator/script_check.hpp"
#include "labmm/drivers/sim/ur_emulator/script_sink.hpp"
#include "labmm/drivers/sim/ur_emulator/ur_emulator.hpp"
#include "labmm/drivers/ur/primary_codec.hpp"
#include "labmm/drivers/ur/rtde_codec.hpp"
#include "labmm/drivers/ur/wire.hpp"

namespace {
using namespace labmm::drivers::sim;
namespace rtde = labmm::drivers::ur::rtde;
namespace primary = labmm::drivers::ur::primary;
using labmm::core::runtime::ArmSafetyMode;
using labmm::core::runtime::ConnectableStream;
using labmm::core::runtime::IoStatus;
using labmm::core::runtime::OpenStatus;

constexpr std::int64_t kCycleNs = 2'000'000;

struct Rig {
  Rig() {
    UrEmulatorConfig cfg;
    cfg.start_running = true;
    emu = std::make_unique<UrEmulator>(cfg, link.emulator_streams());
    emu->step(0);
  }
  void cycles(int n) {
    for (int i = 0; i < n; ++i) {
      t += kCycleNs;
      emu->step(t);
    }
  }
  static void write(ConnectableStream& s, std::string_view bytes) {
    while (!bytes.empty()) {
      const auto r = s.write_some({reinterpret_cast<const std::byte*>(bytes.data()), bytes.size()});
      ASSERT_EQ(r.status, IoStatus::kOk);
      bytes.remove_prefix(r.bytes);
    }
  }
  static std::string read(ConnectableStream& s) {
    std::string out;
    std::array<std::byte, 4096> buf{};
    while (true) {
      const auto r = s.read_some(buf);
      if (r.status != IoStatus::kOk) {
        return out;
      }
      out.append(reinterpret_cast<const char*>(buf.data()), r.bytes);
    }
  }
  MemoryLink link;
  std::unique_ptr<UrEmulator> emu;
  std::int64_t t = 0;
};

// An RTDE client on the in-memory port: frames out, frames in.
struct Rtde {
  explicit Rtde(Rig& r) : rig(r), s(r.link.rtde.client()) {
    EXPECT_EQ(s.open_step(), OpenStatus::kConnected);
  }
  void send(std::size_t n) {
    Rig::write(s, std::string_view(reinterpret_cast<const char*>(out.data()), n));
  }
  // Frames received so far (after stepping the emulator once).
  std::vector<std::pair<std::uint8_t, std::string>> frames(int cycles = 1) {
    rig.cycles(cycles);
    buf += Rig::read(s);
    std::vector<std::pair<std::uint8_t, std::string>> got;
    while (true) {
      rtde::FrameView f;
      std::size_t used = 0;
      if (rtde::next_frame(labmm::drivers::ur::as_bytes(buf), f, used) !=
          rtde::FrameResult::kFrame) {
        return got;
      }
      got.emplace_back(
          f.type, std::string(reinterpret_cast<const char*>(f.payload.data()), f.payload.size()));
      buf.erase(0, used);
    }
  }
  std::pair<std::uint8_t, std::string> reply() {
    for (int i = 0; i < 10; ++i) {
      for (auto& f : frames()) {
        if (f.first != rtde::kDataPackage && f.first != rtde::kTextMessage) {
          return f;
        }
      }
    }
    return {0, {}};
  }
  static std::span<const std::byte> bytes(const std::string& s) {
    return {reinterpret_cast<const std::byte*>(s.data()), s.size()};
  }
  void protocol2() {
    send(rtde::write_request_protocol_version(out, 2));
    ASSERT_EQ(reply().first, rtde::kRequestProtocolVersion);
  }
  rtde::SetupReply setup_outputs(double hz, std::string_view names) {
    send(rtde::write_setup_outputs(out, 2, hz, names));
    last = reply();
    EXPECT_EQ(last.first, rtde::kSetupOutputs);
    return rtde::parse_setup_reply(bytes(last.second), true).value_or(rtde::SetupReply{});
  }
  rtde::SetupReply setup_inputs(std::string_view names) {
    send(rtde::write_setup_inputs(out, names));
    last = reply();
    EXPECT_EQ(last.first, rtde::kSetupInputs);
    return rtde::parse_setup_reply(bytes(last.second), true).value_or(rtde::SetupReply{});
  }
  Rig& rig;
  ConnectableStream& s;
  std::string buf;
  std::pair<std::uint8_t, std::string> last;
  std::array<std::byte, 65536> out{};
};

TEST(RtdeFidelity, TheFirstIntervalIsAWholeInterval) {
  Rig rig;
  Rtde c(rig);
  c.protocol2();
  ASSERT_EQ(c.setup_outputs(25.0, "timestamp").recipe_id, 1);
  c.send(rtde::write_start(c.out));
  std::vector<double> stamps;
  for (int i = 0; i < 200 && stamps.size() < 4; ++i) {
    for (auto& f : c.frames()) {
      if (f.first == rtde::kDataPackage) {
        stamps.push_back(rtde::read_double(Rtde::bytes(f.second).subspan(1), 0));
      }
    }
  }
  ASSERT_EQ(stamps.size(), 4U);
  for (std::size_t i = 1; i < stamps.size(); ++i) {
    EXPECT_NEAR(stamps[i] - stamps[i - 1], 0.040, 1e-9) << "interval " << i;
  }
}

TEST(RtdeFidelity, StandardDigitalOutputsAppearInTheOutputBits) {
  Rig rig;
  Rtde c(rig);
  c.protocol2();
  ASSERT_EQ(c.setup_outputs(500.0, "actual_digital_output_bits").recipe_id, 1);
  const auto in = c.setup_inputs(
      "standard_digital_output_mask,standard_digital_output,tool_digital_output_mask,"
      "tool_digital_output");
  ASSERT_EQ(in.recipe_id, 1);
  c.send(rtde::write_start(c.out));
  auto write_outputs = [&](std::uint8_t mask, std::uint8_t value, std::uint8_t tool_mask,
                           std::uint8_t tool) {
    const std::array<std::byte, 4> v{std::byte{mask}, std::byte{value}, std::byte{tool_mask},
                                     std::byte{tool}};
    c.send(rtde::write_data_package(c.out, true, 1, v));
  };
  auto bits = [&] {
    std::uint64_t b = ~0ULL;
    for (auto& f : c.frames(2)) {
      if (f.first == rtde::kDataPackage) {
        b = rtde::read_uint64(Rtde::bytes(f.second).subspan(1), 0);
      }
    }
    return b;
  };
  write_outputs(0x05, 0x04, 0, 0);
  EXPECT_EQ(bits(), 0x04U);
  write_outputs(0x01, 0xFF, 0x02, 0x02);  // only output 0 and tool output 1 change
  EXPECT_EQ(bits(), 0x05U | (0x2U << 16));
}

TEST(RtdeFidelity, SeventyInputFieldsAreServedWhole) {
  Rig rig;
  Rtde c(rig);
  c.protocol2();
  std::string names;
  for (int i = 0; i < 48; ++i) {
    if (!names.empty()) {
      names += ',';
    }
    names += "input_int_register_";
    names += std::to_string(i);
  }
  for (int i = 0; i < 22; ++i) {
    names += ",input_double_register_";
    names += std::to_string(i);
  }
  const auto r = c.setup_inputs(names);
  ASSERT_EQ(r.recipe_id, 1);
  EXPECT_EQ(std::count(r.types.begin(), r.types.end(), ',') + 1, 70);
  std::array<std::byte, 48 * 4 + 22 * 8> values{};
  labmm::drivers::ur::BeWriter w(values);
  for (int i = 0; i < 48; ++i) {
    w.i32(i);
  }
  for (int i = 0; i < 22; ++i) {
    w.f64(0.5 * i);
  }
  c.send(rtde::write_data_package(c.out, true, 1, values));
  for (auto& f : c.frames(2)) {
    EXPECT_NE(f.first, rtde::kTextMessage) << f.second;
  }
  EXPECT_EQ(rig.emu->io().input_int[47], 47);
  EXPECT_EQ(rig.emu->io().input_double[21], 10.5);
}

TEST(RtdeFidelity, ASetupWhoseReplyWouldNotFitIsRefusedWithAReply) {
  Rig rig;
  Rtde c(rig);
  c.protocol2();
  // 1,800 unknown names: more than 2048 bytes of names (in a request that fits a package).
  std::string many;
  for (int i = 0; i < 1800; ++i) {
    many += i == 0 ? "x" : ",x";
  }
  EXPECT_EQ(c.setup_outputs(125.0, many).recipe_id, 0);
  EXPECT_EQ(c.setup_inputs(many).recipe_id, 0);
  // Within 2048 bytes of names, but 1,000 NOT_FOUNDs would be a 10 kB reply.
  std::string short_names;
  for (int i = 0; i < 1000; ++i) {
    short_names += i == 0 ? "q" : ",q";
  }
  EXPECT_EQ(c.setup_outputs(125.0, short_names).recipe_id, 0);
  // The session still works.
  EXPECT_EQ(c.setup_outputs(125.0, "timestamp").recipe_id, 1);
}

TEST(RtdeFidelity, ANanFrequencyIsRefused) {
  Rig rig;
  Rtde c(rig);
  c.protocol2();
  EXPECT_EQ(c.setup_outputs(std::numeric_limits<double>::quiet_NaN(), "timestamp").recipe_id, 0);
  c.send(rtde::write_start(c.out));
  const auto st = c.reply();
  ASSERT_EQ(st.first, rtde::kStart);
  EXPECT_FALSE(rtde::parse_accepted(Rtde::bytes(st.second)).value_or(true));
}

TEST(DashboardFidelity, AnswersTheCommandsUrClientsSend) {
  Rig rig;
  auto& e = *rig.emu;
  EXPECT_EQ(e.on_dashboard("popup hello there"), "showing popup");
  EXPECT_EQ(e.on_dashboard("close popup"), "closing popup");
  EXPECT_EQ(e.on_dashboard("addToLog a line for the log"), "Added log message");
  EXPECT_EQ(e.on_dashboard("saveLog"), "Log saved to disk");
  EXPECT_EQ(e.on_dashboard("get operational mode"), "NONE");
  EXPECT_EQ(e.on_dashboard("generate flight report controller"),
            "Generating flight report: controller");
  EXPECT_EQ(e.on_dashboard("generate support file /programs"),
            "Generating support file: /programs");
  EXPECT_EQ(e.on_dashboard("load installation lab.installation"),
            "Loading installation: lab.installation");
  EXPECT_EQ(e.on_dashboard("load /programs/sub/pick.urp"),
            "Loading program: /programs/sub/pick.urp");
  EXPECT_EQ(e.on_dashboard("programState"), "STOPPED pick.urp");
  EXPECT_EQ(e.on_dashboard("shutdown"), "Shutting down");
  EXPECT_EQ(e.model().powered(), false);
  const auto& log = e.log();
  EXPECT_NE(std::find(log.begin(), log.end(), "popup: hello there"), log.end());
  EXPECT_NE(std::find(log.begin(), log.end(), "log: a line for the log"), log.end());
}

TEST(DashboardFidelity, APipelineThatReadsLateLosesNoReply) {
  Rig rig;
  auto& s = rig.link.dashboard.client();
  ASSERT_EQ(s.open_step(), OpenStatus::kConnected);
  rig.cycles(1);
  constexpr int kCommands = 1000;
  std::string pending;
  for (int i = 0; i < kCommands; ++i) {
    pending += "robotmode\n";
  }
  std::string got;
  for (int k = 0; k < 5000 && std::count(got.begin(), got.end(), '\n') < kCommands + 1; ++k) {
    if (!pending.empty()) {
      const auto r = s.write_some(labmm::drivers::ur::as_bytes(pending));
      pending.erase(0, r.bytes);
    }
    rig.cycles(1);
    if (k % 20 == 19) {  // the client reads its replies only now and then
      got += Rig::read(s);
    }
  }
  got += Rig::read(s);
  EXPECT_EQ(std::count(got.begin(), got.end(), '\n'), kCommands + 1);  // + the greeting
}

struct Recorder : ScriptSink {
  std::vector<std::string> commands;
  std::vector<std::pair<std::string, std::string>> programs;
  void on_script_command(std::string_view l) override { commands.emplace_back(l); }
  void on_program(std::string name, std::string text) override {
    programs.emplace_back(std::move(name), std::move(text));
  }
};

// A program as UR's manual writes them, with conditions and calls over several lines.
constexpr const char* kMultiLine = R"(def sorter():
  global count = 0
  while (count < 3):
    value = read_input_integer_register(
      24)
    if value == 1 or
       value == 2:
      set_standard_digital_out(0, True)
    elif (value == 3 or
          value == 4 or
          value == 5):
      set_standard_digital_out(1, True)
    else:
      textmsg("other value: ", value)
    end
    count = count +
      1
  end
end
stop program
)";

TEST(ScriptFidelity, AConditionOverSeveralLinesIsOneStatement) {
  Recorder r;
  ScriptAssembler a(r);
  a.feed(kMultiLine);
  ASSERT_EQ(r.programs.size(), 1U);
  EXPECT_EQ(r.programs[0].first, "sorter");
  EXPECT_EQ(r.programs[0].second.substr(r.programs[0].second.size() - 4), "end\n");
  ASSERT_EQ(r.commands.size(), 1U);
  EXPECT_EQ(r.commands[0], "stop program");
  EXPECT_FALSE(check_urscript(r.programs[0].second).has_value())
      << check_urscript(r.programs[0].second)->text;
}

TEST(ScriptFidelity, SyntaxErrorsAreFoundWithTheirLine) {
  struct Case {
    const char* program;
    std::uint32_t line;
  };
  const Case cases[] = {
      {"def a():\n  movej([0, 0, 0, 0, 0, 0], a=1.2\n  textmsg(\"x\")\nend\n", 2},
      {"def b():\n  if True\n    textmsg(\"y\")\n  end\nend\n", 2},
      {"def c():\n  x = 1\n  elif x == 1:\n  end\nend\n", 3},
      {"def d():\n  textmsg(\"unclosed)\nend\n", 2},
      {"def e():\n  y = = 2\nend\n", 2},
      {"def f():\n  while True:\n    sync()\nend\n", 4},
  };
  for (const auto& c : cases) {
    const auto err = check_urscript(c.program);
    ASSERT_TRUE(err.has_value()) << c.program;
    EXPECT_EQ(err->line, c.line) << c.program;
    EXPECT_EQ(err->text.rfind("syntax_error_on_line:" + std::to_string(c.line) + ":", 0), 0U)
        << err->text;
  }
}

TEST(ScriptFidelity, AWrongProgramIsReportedOnThePrimaryPortAndNotStarted) {
  Rig rig;
  auto& p = rig.link.primary.client();
  ASSERT_EQ(p.open_step(), OpenStatus::kConnected);
  rig.cycles(1);
  Rig::read(p);
  Rig::write(p, "def broken():\n  textmsg(\"one\")\n  movej([0, 0, 0, 0, 0, 0]\n  sync()\nend\n");
  rig.cycles(2);
  const std::string in = Rig::read(p);
  bool found = false;
  std::string_view rest = in;
  while (!rest.empty()) {
    primary::FrameView f;
    std::size_t used = 0;
    if (primary::next_frame(labmm::drivers::ur::as_bytes(rest), f, used) !=
        primary::FrameResult::kFrame) {
      break;
    }
    rest.remove_prefix(used);
    if (f.type != primary::kRobotMessage) {
      continue;
    }
    const auto m = primary::parse_robot_message(f.payload);
    if (m && m->type == primary::kRuntimeException) {
      const auto ex = primary::parse_runtime_exception(m->body);
      ASSERT_TRUE(ex);
      EXPECT_EQ(ex->line, 3U);
      EXPECT_NE(std::string(ex->text).find("syntax_error_on_line:3:"), std::string::npos);
      found = true;
    }
  }
  EXPECT_TRUE(found) << "no RUNTIME_EXCEPTION on the primary port";
  EXPECT_FALSE(rig.emu->io().program_running);
}

TEST(ScriptFidelity, AOneLineProtectiveStopStopsTheArm) {
  Rig rig;
  auto& p = rig.link.primary.client();
  ASSERT_EQ(p.open_step(), OpenStatus::kConnected);
  Rig::write(p, "protective_stop()\n");
  rig.cycles(2);
  EXPECT_EQ(rig.emu->model().safety_mode(), ArmSafetyMode::kProtectiveStop);
}

TEST(ScriptFidelity, ALargeProgramIsReadInLinearTime) {
  // 400 kB of keyword arguments naming variables (each once a full scan before) and of
  // unclosed string openings.
  std::string prog = "def big():\n";
  while (prog.size() < 400'000) {
    prog += "  servoj(q, t=step_var, lookahead_time=la_var, gain=g_var)\n  textmsg((\"a)\n";
  }
  prog += "end\n";
  const auto t0 = std::chrono::steady_clock::now();
  (void)parse_external_control(prog);
  Recorder r;
  ScriptAssembler a(r);
  a.feed(prog);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(s, 0.5) << "reading a 400 kB program took " << s << " s";
}

}  // namespace
