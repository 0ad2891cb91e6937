// The counting allocator counts every way a test's code can allocate: operator new (once, not
// again in the malloc beneath it) and the C allocator that C libraries use.
#include <gtest/gtest.h>

#include <cstdlib>
#include <memory>
#include <vector>

#include "labmm/test/counting_allocator.hpp"

namespace {
// Keeps the compiler from eliding an allocation whose result is unused.
void* volatile g_sink = nullptr;
}  // namespace

TEST(CountingAllocator, CountsTheCAllocator) {
  const auto c0 = labmm::test::c_allocation_count();
  const auto a0 = labmm::test::allocation_count();
  const auto f0 = labmm::test::deallocation_count();
  void* m = std::malloc(40);
  g_sink = m;
  void* c = std::calloc(4, 10);
  g_sink = c;
  m = std::realloc(m, 4000);
  g_sink = m;
  void* al = std::aligned_alloc(64, 128);
  g_sink = al;
  void* pm = nullptr;
  ASSERT_EQ(::posix_memalign(&pm, 64, 100), 0);
  EXPECT_EQ(labmm::test::allocation_count() - a0, 5);
  EXPECT_EQ(labmm::test::c_allocation_count() - c0, 5);
  EXPECT_EQ(labmm::test::deallocation_count() - f0, 1);  // the realloc's old block
  std::free(m);
  std::free(c);
  std::free(al);
  std::free(pm);
  std::free(nullptr);
  EXPECT_EQ(labmm::test::deallocation_count() - f0, 5);
}

TEST(CountingAllocator, CountsOperatorNewOnce) {
  const auto c0 = labmm::test::c_allocation_count();
  const auto a0 = labmm::test::allocation_count();
  const auto f0 = labmm::test::deallocation_count();
  auto p = std::make_unique<int>(3);
  g_sink = p.get();
  std::vector<double> v(100);
  g_sink = v.data();
  EXPECT_EQ(labmm::test::allocation_count() - a0, 2);
  EXPECT_EQ(labmm::test::c_allocation_count() - c0, 0);  // not again in the malloc beneath
  p.reset();
  v = {};
  v.shrink_to_fit();
  EXPECT_EQ(labmm::test::deallocation_count() - f0, 2);
}
