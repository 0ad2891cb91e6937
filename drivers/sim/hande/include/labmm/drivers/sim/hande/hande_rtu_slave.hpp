#pragma once
// The simulated Hand-E's Modbus RTU slave: one request frame in, one response frame out (or
// none, as a real slave: a frame with a bad CRC, for another slave, or a broadcast).
#include <cstddef>
#include <cstdint>
#include <span>

#include "labmm/drivers/sim/hande/simulated_hande.hpp"

namespace labmm::drivers::sim {

struct RtuSlaveStats {
  std::uint32_t frames = 0;      // well-formed frames for this slave
  std::uint32_t crc_errors = 0;  // frames dropped for their CRC
  std::uint32_t malformed = 0;   // frames dropped as malformed
  std::uint32_t exceptions = 0;  // exception responses sent
  std::uint32_t other_slave = 0;
};

class HandeRtuSlave {
 public:
  HandeRtuSlave(SimulatedHande& hande, std::uint8_t slave_id) : hande_(hande), id_(slave_id) {}

  // Answers one complete request frame at time now_ns. Returns the response length written to
  // `response` (at least kRtuMaxFrame bytes), 0 for no response.
  std::size_t handle(std::span<const std::uint8_t> frame, std::int64_t now_ns,
                     std::span<std::uint8_t> response);

  const RtuSlaveStats& stats() const { return stats_; }
  std::uint8_t slave_id() const { return id_; }

 private:
  SimulatedHande& hande_;
  std::uint8_t id_;
  RtuSlaveStats stats_{};
};

}  // namespace labmm::drivers::sim
