#include "commands/json_error.hpp"

#include <cstdio>
#include <nlohmann/json.hpp>

namespace labmm::firmware {

void print_json_error(const std::string& kind, const std::string& message) {
  // A message from a file or argument may hold bytes that are not UTF-8: replace them rather
  // than throw while reporting an error.
  const nlohmann::json doc = {{"ok", false}, {"error", {{"kind", kind}, {"message", message}}}};
  std::printf("%s\n", doc.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace).c_str());
  std::fflush(stdout);
}

}  // namespace labmm::firmware
