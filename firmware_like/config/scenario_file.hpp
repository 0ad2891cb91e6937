#pragma once
// Scenario files (YAML) for the simulation: the document is a map whose keys mirror
// drivers::sim::world::Scenario (docs/sim.md; docs/scenarios/default.yaml is the embedded
// default scene spelled out). A key that is absent keeps the default scene's value; an unknown
// key, a value of the wrong type and a value outside its range are ConfigErrors naming the key
// path (scenario.object.mass_kg, scenario.motion.waypoints[2].t_s).
#include <string>

#include "config/config_error.hpp"
#include "labmm/drivers/sim/world/scenario.hpp"

namespace labmm::firmware::config {

// Parses a scenario document; throws ConfigError.
drivers::sim::world::Scenario parse_scenario_yaml(const std::string& text);

// Reads and parses a scenario file; throws ConfigError (also for a file that cannot be read).
drivers::sim::world::Scenario load_scenario(const std::string& path);

}  // namespace labmm::firmware::config
