#pragma once
// The simulated Hand-E served on a byte stream from its own thread, on the steady clock: what
// the pty tests and `labmm gripper --simulated` run on the master side of a pseudo-terminal.
// Not for the cyclic path (it locks): the lock only guards the model against the test's
// injections.
#include <atomic>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>

#include "labmm/core/runtime/hal/byte_stream.hpp"
#include "labmm/drivers/sim/hande/hande_rtu_slave.hpp"
#include "labmm/drivers/sim/hande/hande_stream_server.hpp"
#include "labmm/drivers/sim/hande/simulated_hande.hpp"

namespace labmm::drivers::sim {

class HandeServerThread {
 public:
  HandeServerThread(core::runtime::ByteStream& stream, const SimulatedHandeConfig& config,
                    std::uint8_t slave_id);
  ~HandeServerThread();
  HandeServerThread(const HandeServerThread&) = delete;
  HandeServerThread& operator=(const HandeServerThread&) = delete;

  // Runs f with the model and the server, between two polls.
  void with(const std::function<void(SimulatedHande&, HandeRtuSlave&, HandeStreamServer&)>& f);

 private:
  void run();

  SimulatedHande hande_;
  HandeRtuSlave slave_;
  HandeStreamServer server_;
  std::mutex mutex_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace labmm::drivers::sim
