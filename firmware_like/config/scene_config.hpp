#pragma once
// Scene files (YAML) for the collision model. planners/ does no file I/O, so the file is read
// and checked here and handed over as a plain collision::Scene. Format: docs/planners.md and
// tests/data/planners/lab_scene.yaml. Every error names the object and the key.
#include <stdexcept>
#include <string>

#include "labmm/planners/collision/scene.hpp"

namespace labmm::firmware::config {

struct SceneError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Parses a scene document; throws SceneError naming the offending key.
planners::collision::Scene parse_scene_yaml(const std::string& text);

// Reads and parses a scene file; throws SceneError (also for a missing file).
planners::collision::Scene load_scene_file(const std::string& path);

}  // namespace labmm::firmware::config
