#pragma once
// A counting global allocator for tests that prove a cyclic path does not allocate. Link the
// target labmm_test_counting_allocator: it replaces the global operator new/delete (plain, array,
// sized and over-aligned forms) and glibc's C allocator (malloc, calloc, realloc, free, memalign,
// aligned_alloc, posix_memalign: C libraries such as OpenCV, NLopt and libmodbus allocate there)
// in its own translation unit, so the compiler never sees a replaced new and the matching free
// together (GCC's -Wmismatched-new-delete misfires when they are inlined into one function).
// In the sanitizer trees, whose ASan and TSan own malloc, only operator new/delete are replaced
// (forwarding to their malloc) and the C allocator's share reads 0.
#include <cstdint>

namespace labmm::test {

// Allocations since the program started (any thread): calls of the global operator new (any
// form) and of the C allocator (malloc, calloc, realloc, the aligned forms).
std::int64_t allocation_count();

// Frees of a non-null pointer since the program started (any thread): operator delete (any
// form), free, and a realloc that moved or released its block. Freeing in a cyclic path is as
// forbidden as allocating there.
std::int64_t deallocation_count();

// The C allocator's share of the two counts above (malloc, calloc, realloc, free and the aligned
// forms called directly: C libraries such as NLopt, OpenCV, Bullet): a test whose figure excludes
// a library's documented mallocs subtracts these and says so.
std::int64_t c_allocation_count();
std::int64_t c_deallocation_count();

}  // namespace labmm::test
