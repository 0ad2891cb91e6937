#include "labmm/drivers/sim/hande/hande_server_thread.hpp"

#include <chrono>

namespace labmm::drivers::sim {

HandeServerThread::HandeServerThread(core::runtime::ByteStream& stream,
                                     const SimulatedHandeConfig& config, std::uint8_t slave_id)
    : hande_(config), slave_(hande_, slave_id), server_(stream, slave_) {
  thread_ = std::thread([this] { run(); });
}

HandeServerThread::~HandeServerThread() {
  stop_.store(true);
  thread_.join();
}

void HandeServerThread::with(
    const std::function<void(SimulatedHande&, HandeRtuSlave&, HandeStreamServer&)>& f) {
  const std::lock_guard<std::mutex> lock(mutex_);
  f(hande_, slave_, server_);
}

void HandeServerThread::run() {
  const auto t0 = std::chrono::steady_clock::now();
  while (!stop_.load()) {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      const std::int64_t now_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                                      std::chrono::steady_clock::now() - t0)
                                      .count();
      hande_.step(now_ns);
      server_.poll(now_ns);
    }
    // 100 us: well under one character time at 115200 baud x 10 bytes, so answers are prompt.
    std::this_thread::sleep_for(std::chrono::microseconds(100));
  }
}

}  // namespace labmm::drivers::sim
