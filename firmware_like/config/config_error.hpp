#pragma once
// A configuration error. Its message names the key path first, e.g.
// `scenario.object.mass_kg: 2.5 is outside [0.3, 1.0]` or `robot.arm.hots: unknown key`; commands
// print it and exit 2 before anything moves.
#include <stdexcept>

namespace labmm::firmware {

struct ConfigError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace labmm::firmware
