// Figures of the Hand-E driver:
//   - a status read (function 3, 3 registers) through libmodbus RTU over a pty to the simulated
//     Hand-E: the round trip from try_start to a completed reply, as the cyclic task sees it;
//   - the cost of HandeDriver::step() on the cyclic path with that real port (the exchange runs
//     on the I/O thread; step only moves a request and a reply through the atomic slot);
//   - one in-process simulated exchange (encode, slave, decode): the simulation's cost per poll;
//   - the peer: the same status read done the common way, libmodbus called synchronously from the
//     loop (modbus_read_registers on the same pty and simulated gripper). The ratio is what the
//     cyclic task pays per step with the I/O thread against what it would pay blocking.
#include <modbus/modbus.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "labmm/drivers/gripper/hande_driver.hpp"
#include "labmm/drivers/gripper/hande_registers.hpp"
#include "labmm/drivers/gripper/modbus_rtu_port.hpp"
#include "labmm/drivers/linux/pty_pair.hpp"
#include "labmm/drivers/sim/hande/hande_server_thread.hpp"
#include "labmm/drivers/sim/hande/sim_register_port.hpp"

namespace g = labmm::drivers::gripper;
namespace sim = labmm::drivers::sim;
namespace rt = labmm::core::runtime;
using Clock = std::chrono::steady_clock;

namespace {

double ns_since(Clock::time_point t) {
  return static_cast<double>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - t).count());
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1));
  return v[i];
}

}  // namespace

int main(int argc, char** argv) {
  const int reads = argc > 1 ? std::atoi(argv[1]) : 2000;
  std::string error;
  auto pty = labmm::drivers::linux::PtyPair::open(error);
  if (!pty) {
    std::fprintf(stderr, "bench_gripper: %s\n", error.c_str());
    return 1;
  }
  sim::SimulatedHandeConfig sc;
  sc.activation_duration_ns = 100'000'000;
  auto server = std::make_unique<sim::HandeServerThread>(*pty, sc, 9);
  g::HandeConfig cfg;
  cfg.device = pty->slave_path();
  cfg.response_timeout_ns = 200'000'000;
  auto port = g::ModbusRtuPort::open(cfg, error);
  if (!port) {
    std::fprintf(stderr, "bench_gripper: %s\n", error.c_str());
    return 1;
  }

  // 1. Round trips of a status read.
  std::vector<double> rtt_us;
  int failures = 0;
  rt::RegisterRequest req;
  req.address = g::kStatusAddress;
  req.count = g::kBlockRegisters;
  for (int i = 0; i < reads; ++i) {
    const auto t = Clock::now();
    port->try_start(req, 0);
    rt::RegisterReply reply;
    while (!port->try_complete(reply, 0)) std::this_thread::yield();
    if (reply.status != rt::RegisterStatus::kOk) ++failures;
    rtt_us.push_back(ns_since(t) / 1000.0);
  }

  // 2. step() on the cyclic path, 1 kHz for 2 s, through an activation and two moves.
  std::vector<double> step_ns;
  {
    g::HandeConfig dc = cfg;
    dc.poll_period_ns = 2'000'000;
    g::HandeDriver driver(*port, dc);
    const auto t0 = Clock::now();
    driver.activate();
    for (int i = 0; i < 2000; ++i) {
      if (i == 400) driver.close(0.15, 60);
      if (i == 1200) driver.open(0.15, 60);
      const auto t = Clock::now();
      driver.step(std::chrono::duration_cast<std::chrono::nanoseconds>(t - t0).count());
      step_ns.push_back(ns_since(t));
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    if (!driver.status().activated) ++failures;
  }
  port.reset();

  // 4. The peer: blocking libmodbus on the task's own thread, same device, same gripper.
  std::vector<double> blocking_ns;
  {
    modbus_t* ctx = modbus_new_rtu(cfg.device.c_str(), cfg.baud, 'N', 8, 1);
    if (ctx == nullptr || modbus_set_slave(ctx, 9) != 0 || modbus_connect(ctx) != 0) {
      std::fprintf(stderr, "bench_gripper: libmodbus peer: %s\n", modbus_strerror(errno));
      return 1;
    }
    modbus_set_response_timeout(ctx, 0, 200'000);
    std::array<std::uint16_t, 3> regs{};
    for (int i = 0; i < reads; ++i) {
      const auto t = Clock::now();
      if (modbus_read_registers(ctx, g::kStatusAddress, 3, regs.data()) != 3) ++failures;
      blocking_ns.push_back(ns_since(t));
    }
    modbus_close(ctx);
    modbus_free(ctx);
  }
  server.reset();

  // 3. In-process simulated exchanges.
  std::vector<double> sim_ns;
  {
    sim::SimulatedHande hande(sc);
    sim::HandeRtuSlave slave(hande, 9);
    sim::SimRegisterPort sport(slave);
    std::int64_t t = 0;
    for (int i = 0; i < 100000; ++i) {
      const auto c = Clock::now();
      sport.try_start(req, t);
      rt::RegisterReply reply;
      sport.try_complete(reply, t += 1000);
      sim_ns.push_back(ns_since(c));
    }
  }

  std::printf("reads %d, failures %d\n", reads, failures);
  std::printf("RESULT gripper_pty_status_read_us_p50 %.1f us\n", quantile(rtt_us, 0.5));
  std::printf("RESULT gripper_pty_status_read_us_p99 %.1f us\n", quantile(rtt_us, 0.99));
  std::printf("RESULT gripper_step_ns_p50 %.0f ns\n", quantile(step_ns, 0.5));
  std::printf("RESULT gripper_step_ns_p99 %.0f ns\n", quantile(step_ns, 0.99));
  std::printf("RESULT gripper_step_ns_max %.0f ns\n", quantile(step_ns, 1.0));
  std::printf("RESULT gripper_sim_exchange_ns_p50 %.0f ns\n", quantile(sim_ns, 0.5));
  std::printf("RESULT gripper_blocking_libmodbus_read_ns_p50 %.0f ns\n",
              quantile(blocking_ns, 0.5));
  std::printf("RESULT gripper_step_vs_blocking_libmodbus_ratio %.4f x\n",
              quantile(step_ns, 0.5) / quantile(blocking_ns, 0.5));
  return failures == 0 ? 0 : 1;
}
