#pragma once
// A counting global allocator for tests that prove a cyclic path does not allocate. Link the
// target labmm_test_counting_allocator: it replaces the global operator new/delete (plain, array,
// sized and over-aligned forms) in its own translation unit, so the compiler never sees a
// replaced new and the matching free together (GCC's -Wmismatched-new-delete misfires when they
// are inlined into one function).
#include <cstdint>

namespace labmm::test {

// Calls of the global operator new (any form) since the program started (any thread).
std::int64_t allocation_count();

// Calls of the global operator delete (any form) with a non-null pointer since the program
// started (any thread): freeing in a cyclic path is as forbidden as allocating there.
std::int64_t deallocation_count();

}  // namespace labmm::test
