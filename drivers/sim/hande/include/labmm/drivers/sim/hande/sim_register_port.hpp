#pragma once
// The simulation's RegisterPort: each request is encoded as a real RTU frame, answered by the
// simulated Hand-E's slave in-process, and the answer decoded, all at the next try_complete()
// (one step of latency, deterministic, no threads). A dropped or corrupted answer can be
// injected, as on the pty.
#include <array>
#include <cstddef>
#include <cstdint>

#include "labmm/core/runtime/hal/register_port.hpp"
#include "labmm/drivers/sim/hande/hande_rtu_slave.hpp"

namespace labmm::drivers::sim {

class SimRegisterPort final : public core::runtime::RegisterPort {
 public:
  explicit SimRegisterPort(HandeRtuSlave& slave) : slave_(slave) {}

  bool try_start(const core::runtime::RegisterRequest& request, std::int64_t now_ns) override;
  bool try_complete(core::runtime::RegisterReply& reply, std::int64_t now_ns) override;
  bool busy() const override { return pending_; }

  void drop_next(std::uint32_t n) { drop_next_ = n; }        // answered with kTimeout
  void corrupt_next(std::uint32_t n) { corrupt_next_ = n; }  // a bit flipped in the answer
  std::uint32_t exchanges() const { return exchanges_; }

 private:
  HandeRtuSlave& slave_;
  bool pending_ = false;
  std::uint8_t function_ = 0;
  std::array<std::uint8_t, gripper::kRtuMaxFrame> request_{};
  std::size_t request_size_ = 0;
  std::uint32_t drop_next_ = 0;
  std::uint32_t corrupt_next_ = 0;
  std::uint32_t exchanges_ = 0;
};

}  // namespace labmm::drivers::sim
