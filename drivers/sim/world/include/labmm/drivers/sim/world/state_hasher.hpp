#pragma once
// The world's state hash: core/runtime's FNV-1a over bit patterns.
#include "labmm/core/runtime/fnv1a_hasher.hpp"

namespace labmm::drivers::sim::world {

using StateHasher = core::runtime::Fnv1aHasher;

}  // namespace labmm::drivers::sim::world
