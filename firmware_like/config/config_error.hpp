#pragma once
// The error of every configuration file labmm reads (scenarios, the robot configuration): its
// message names the key path and what is wrong, e.g.
//   scenario.object.mass_kg: 2.5 is outside [0.3, 1.0]
//   scenario.objekt: unknown key
// Commands turn it into exit code 2 (bad input), printing the message.
#include <stdexcept>
#include <string>

namespace labmm::firmware::config {

struct ConfigError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace labmm::firmware::config
