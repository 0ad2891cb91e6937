#include "labmm/test/counting_allocator.hpp"

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <new>

#ifndef LABMM_SANITIZER_BUILD
// glibc's own allocator under its exported second names: the replacements below forward to
// them, so nothing here calls the interposed malloc (no recursion, no double count).
extern "C" {
void* __libc_malloc(std::size_t n);                    // NOLINT(bugprone-reserved-identifier)
void* __libc_calloc(std::size_t n, std::size_t size);  // NOLINT(bugprone-reserved-identifier)
void* __libc_realloc(void* p, std::size_t n);          // NOLINT(bugprone-reserved-identifier)
void* __libc_memalign(std::size_t a, std::size_t n);   // NOLINT(bugprone-reserved-identifier)
void __libc_free(void* p);                             // NOLINT(bugprone-reserved-identifier)
}
#define LABMM_RAW_MALLOC(n) __libc_malloc(n)
#define LABMM_RAW_MEMALIGN(a, n) __libc_memalign((a), (n))
#define LABMM_RAW_FREE(p) __libc_free(p)
#else
// ASan and TSan interpose malloc themselves and own every block: operator new forwards to their
// malloc, and the C allocator is not replaced (its share reads 0 in the sanitizer trees).
#define LABMM_RAW_MALLOC(n) std::malloc(n)
#define LABMM_RAW_MEMALIGN(a, n) std::aligned_alloc((a), ((n) + (a)-1) / (a) * (a))
#define LABMM_RAW_FREE(p) std::free(p)
#endif

namespace {
std::atomic<std::int64_t> g_allocations{0};
std::atomic<std::int64_t> g_deallocations{0};
std::atomic<std::int64_t> g_c_allocations{0};  // of those, through the C allocator
std::atomic<std::int64_t> g_c_deallocations{0};

void count_allocation() {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
}
[[maybe_unused]] void count_c_allocation() {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  g_c_allocations.fetch_add(1, std::memory_order_relaxed);
}
[[maybe_unused]] void count_c_free(const void* p) {
  if (p == nullptr) return;
  g_deallocations.fetch_add(1, std::memory_order_relaxed);
  g_c_deallocations.fetch_add(1, std::memory_order_relaxed);
}

void* counted_alloc(std::size_t n) {
  count_allocation();
  if (void* p = LABMM_RAW_MALLOC(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}

void* counted_alloc_aligned(std::size_t n, std::align_val_t alignment) {
  count_allocation();
  if (void* p = LABMM_RAW_MEMALIGN(static_cast<std::size_t>(alignment), n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}

void counted_free(void* p) {
  if (p != nullptr) g_deallocations.fetch_add(1, std::memory_order_relaxed);
  LABMM_RAW_FREE(p);
}
}  // namespace

#ifndef LABMM_SANITIZER_BUILD
// The C allocator too (glibc supports replacing it: malloc, free, calloc, realloc and the aligned
// forms), so allocations of C libraries — OpenCV's cv::fastMalloc, NLopt's work arrays,
// libmodbus, Bullet's btAlignedAlloc — are counted like labmm's own operator new. A realloc of a
// block counts as one allocation and one free (it may move the block).
extern "C" {
void* malloc(std::size_t n) {
  count_c_allocation();
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t size) {
  count_c_allocation();
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t n) {
  if (n == 0 && p != nullptr) {
    count_c_free(p);
    __libc_free(p);
    return nullptr;
  }
  count_c_allocation();
  count_c_free(p);
  return __libc_realloc(p, n);
}
void free(void* p) {
  count_c_free(p);
  __libc_free(p);
}
void* memalign(std::size_t a, std::size_t n) {
  count_c_allocation();
  return __libc_memalign(a, n);
}
void* aligned_alloc(std::size_t a, std::size_t n) {
  count_c_allocation();
  return __libc_memalign(a, n);
}
int posix_memalign(void** out, std::size_t a, std::size_t n) {
  if (a < sizeof(void*) || (a & (a - 1)) != 0) return EINVAL;
  count_c_allocation();
  void* p = __libc_memalign(a, n);
  if (p == nullptr) return ENOMEM;
  *out = p;
  return 0;
}
}
#endif  // LABMM_SANITIZER_BUILD

namespace labmm::test {
std::int64_t allocation_count() {
  return g_allocations.load(std::memory_order_relaxed);
}
std::int64_t deallocation_count() {
  return g_deallocations.load(std::memory_order_relaxed);
}
std::int64_t c_allocation_count() {
  return g_c_allocations.load(std::memory_order_relaxed);
}
std::int64_t c_deallocation_count() {
  return g_c_deallocations.load(std::memory_order_relaxed);
}
}  // namespace labmm::test

void* operator new(std::size_t n) {
  return counted_alloc(n);
}
void* operator new[](std::size_t n) {
  return counted_alloc(n);
}
void* operator new(std::size_t n, std::align_val_t a) {
  return counted_alloc_aligned(n, a);
}
void* operator new[](std::size_t n, std::align_val_t a) {
  return counted_alloc_aligned(n, a);
}
void operator delete(void* p) noexcept {
  counted_free(p);
}
void operator delete[](void* p) noexcept {
  counted_free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  counted_free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  counted_free(p);
}
void operator delete(void* p, std::align_val_t) noexcept {
  counted_free(p);
}
void operator delete[](void* p, std::align_val_t) noexcept {
  counted_free(p);
}
void operator delete(void* p, std::size_t, std::align_val_t) noexcept {
  counted_free(p);
}
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept {
  counted_free(p);
}
