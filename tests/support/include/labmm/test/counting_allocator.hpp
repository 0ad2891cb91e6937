#pragma once
// A counting global allocator for tests that prove a cyclic path does not allocate. Link the
// target labmm_test_counting_allocator: it replaces the global operator new/delete in its own
// translation unit, so the compiler never sees a replaced new and the matching free together
// (GCC's -Wmismatched-new-delete misfires when they are inlined into one function).
#include <cstdint>

namespace labmm::test {

// Calls of the global operator new since the program started (any thread).
std::int64_t allocation_count();

}  // namespace labmm::test
