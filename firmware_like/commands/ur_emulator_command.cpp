// `labmm ur-emulator`: a UR controller on the real ports (29999, 30001, 30002, 30004, shifted by
// --port-offset), running the emulator's controller cycle in real time (2 ms e-Series, 8 ms
// CB3) until SIGINT/SIGTERM or --duration. Prints one JSON line when it listens. Each robot port
// serves up to kClientsPerPort clients at once (more wait in the listen backlog until one
// leaves); on a full port the client idle longest beyond --idle-timeout is closed.
#include <nlohmann/json.hpp>

#include <array>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "commands/commands.hpp"
#include "commands/option_checks.hpp"
#include "labmm/drivers/linux/tcp_client_stream.hpp"
#include "labmm/drivers/linux/tcp_listener.hpp"
#include "labmm/drivers/linux/tcp_server_stream.hpp"
#include "labmm/drivers/sim/ur_emulator/ur_emulator.hpp"

namespace labmm::firmware {
namespace {

constexpr int kClientsPerPort = 8;
constexpr int kHighestBasePort = 30004;

std::atomic<bool> g_stop{false};
void on_signal(int) {
  g_stop = true;
}

// The URScript's sockets to the PC: one TCP client per (host, port), made on first use.
class TcpFactory final : public drivers::sim::StreamFactory {
 public:
  core::runtime::ConnectableStream* client(std::string_view host, std::uint16_t port) override {
    auto& slot = clients_[{std::string(host), port}];
    if (!slot) {
      slot = std::make_unique<drivers::linux::TcpClientStream>(std::string(host), port);
    }
    return slot.get();
  }

 private:
  std::map<std::pair<std::string, std::uint16_t>, std::unique_ptr<drivers::linux::TcpClientStream>>
      clients_;
};

// One robot port: its listening socket and kClientsPerPort slots taking clients from it.
struct Port {
  Port(const std::string& host, std::uint16_t port) : listener(host, port) {
    for (int i = 0; i < kClientsPerPort; ++i) {
      slots.push_back(std::make_unique<drivers::linux::TcpServerStream>(listener));
      views.push_back(slots.back().get());
    }
  }
  drivers::linux::TcpListener listener;
  std::vector<std::unique_ptr<drivers::linux::TcpServerStream>> slots;
  std::vector<core::runtime::ConnectableStream*> views;
};

}  // namespace

void add_ur_emulator_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("ur-emulator",
                                 "Run an emulated UR controller (RTDE, primary, dashboard) on TCP");
  struct Options {
    std::string host = "127.0.0.1";
    std::string model = "ur5e";
    int port_offset = 0;
    bool running = false;
    double duration_s = 0.0;
    std::string urcap_host;
    int urcap_port = 0;
    double idle_timeout_s = 10.0;
  };
  auto opt = std::make_shared<Options>();
  cmd->add_option("--host", opt->host, "Interface address to listen on")->capture_default_str();
  cmd->add_option("--model", opt->model, "Arm model")
      ->check(CLI::IsMember({"ur5e", "ur5"}))
      ->capture_default_str();
  // The highest port, 30004 + offset, must still be a port (16 bits).
  cmd->add_option("--port-offset", opt->port_offset, "Added to every port (tests side by side)")
      ->check(CLI::Range(0, 65535 - kHighestBasePort));
  cmd->add_flag("--running", opt->running, "Start powered on with the brakes released");
  cmd->add_option("--duration", opt->duration_s, "Stop after this many seconds (0: until a signal)")
      ->check(option_checks::finite_in(0.0, 1e7));
  cmd->add_option("--urcap-host", opt->urcap_host,
                  "PC address the URCap fetches the program from on `play`");
  cmd->add_option("--urcap-port", opt->urcap_port, "Script-sender port for `play`")
      ->check(CLI::Range(0, 65535));
  cmd->add_option("--idle-timeout", opt->idle_timeout_s,
                  "Seconds after which an idle client of a full port is closed (0: never)")
      ->check(option_checks::finite_in(0.0, 86400.0))
      ->capture_default_str();
  cmd->callback([opt, &exit_code] {
    const auto port = [&](int base) { return static_cast<std::uint16_t>(base + opt->port_offset); };
    Port dashboard(opt->host, port(29999));
    Port primary(opt->host, port(30001));
    Port secondary(opt->host, port(30002));
    Port rtde(opt->host, port(30004));
    for (auto* p : {&dashboard, &primary, &secondary, &rtde}) {
      auto& l = p->listener;
      if (!l.resolved()) {
        std::fprintf(stderr,
                     "labmm ur-emulator: --host '%s' is not an IPv4 address or a name "
                     "that resolves to one\n",
                     opt->host.c_str());
        exit_code = 2;
        return;
      }
      if (l.listen_step() != core::runtime::OpenStatus::kConnected) {
        std::fprintf(stderr, "labmm ur-emulator: cannot listen on %s:%u (%s)\n", opt->host.c_str(),
                     static_cast<unsigned>(l.port()), std::strerror(l.last_errno()));
        // Not an address of this machine is bad input; a port taken is a failure.
        exit_code = l.last_errno() == EADDRNOTAVAIL ? 2 : 1;
        return;
      }
    }
    TcpFactory factory;
    drivers::sim::UrEmulatorConfig cfg;
    cfg.model = opt->model == "ur5" ? drivers::sim::ArmModel::kUr5 : drivers::sim::ArmModel::kUr5e;
    cfg.start_running = opt->running;
    cfg.script_sender_host = opt->urcap_host;
    cfg.script_sender_port = static_cast<std::uint16_t>(opt->urcap_port);
    cfg.idle_timeout_s = opt->idle_timeout_s;
    drivers::sim::UrEmulator emu(
        cfg, {dashboard.views, primary.views, secondary.views, rtde.views, factory});
    nlohmann::json ready = {{"listening", true},
                            {"host", opt->host},
                            {"model", opt->model},
                            {"dashboard", port(29999)},
                            {"primary", port(30001)},
                            {"secondary", port(30002)},
                            {"rtde", port(30004)},
                            {"cycle_ns", emu.cycle_ns()},
                            {"clients_per_port", kClientsPerPort}};
    std::printf("%s\n", ready.dump().c_str());
    std::fflush(stdout);
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    using Clock = std::chrono::steady_clock;
    const auto t0 = Clock::now();
    auto next = t0;
    const auto period = std::chrono::nanoseconds(emu.cycle_ns());
    while (!g_stop) {
      const auto now = Clock::now();
      emu.step(std::chrono::duration_cast<std::chrono::nanoseconds>(now - t0).count());
      if (opt->duration_s > 0.0 && now - t0 > std::chrono::duration<double>(opt->duration_s)) {
        break;
      }
      next += period;
      if (next < now) {
        next = now;  // overran: the controller catches up in emu.step, the schedule restarts
      }
      std::this_thread::sleep_until(next);
    }
    exit_code = 0;
  });
}

}  // namespace labmm::firmware
