#pragma once
// The error thrown while a system is being wired or its task table built: a second writer on a
// topic, an unbound task, an infeasible schedule. Wiring happens once, before any cyclic task
// runs, so an exception is the right tool here (never inside a cyclic task).
#include <stdexcept>
#include <string>

namespace labmm::core::runtime {

class WiringError : public std::runtime_error {
 public:
  explicit WiringError(const std::string& what) : std::runtime_error(what) {}
};

}  // namespace labmm::core::runtime
