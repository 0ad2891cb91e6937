#pragma once
// The strict reading every labmm configuration file gets before its keys are looked at.
// yaml-cpp accepts more than a configuration should: it keeps the first of two equal keys and
// silently drops the second, ignores every document after the first, takes a list or a map as
// a key, and passes bytes that are not UTF-8 through to the JSON the commands print. Each of
// those is refused here as a ConfigError naming the key path; the node count is bounded, so
// aliases that fan out (a "billion laughs" document) are refused in microseconds.
#include <cstddef>
#include <string>

#include <yaml-cpp/yaml.h>

#include "config/config_error.hpp"

namespace labmm::firmware::config {

// Nodes one document may hold, counting every alias use (a lab cell's scenario has ~200).
inline constexpr std::size_t kMaxYamlNodes = 100'000;
// Bytes one configuration file may hold (docs/robot.yaml is 5 kB).
inline constexpr std::size_t kMaxConfigFileBytes = 4u << 20;

// Parses `text` as exactly one YAML document and checks it (see above). `root_path` prefixes
// every key path ("scenario" -> scenario.object.texture; "" -> robot.arm.host); `name` names
// the document in errors about the whole of it (a YAML syntax error, with its line; a second
// document). Throws ConfigError.
YAML::Node load_yaml_document(const std::string& text, const std::string& root_path,
                              const std::string& name);

// True when `text` is well-formed UTF-8 (no overlong forms, surrogates or code points above
// U+10FFFF).
bool is_utf8(const std::string& text);

// The contents of a configuration file named by `what` (an option or key): a missing,
// unreadable or non-regular file (a directory) is a ConfigError naming `what` and the path.
std::string read_config_file(const std::string& path, const std::string& what);

}  // namespace labmm::firmware::config
