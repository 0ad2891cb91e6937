// GoogleTest main shared by every labmm test: it takes --cases and --seed (see test_options.hpp)
// and prints them, so a failure report says how to reproduce it.
#include <gtest/gtest.h>

#include <cstdio>

#include "labmm/test/test_options.hpp"

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  if (!labmm::test::parse_options(argc, argv)) return 2;
  const auto& o = labmm::test::options();
  std::printf("labmm test options: --cases %llu --seed %llu\n",
              static_cast<unsigned long long>(o.cases), static_cast<unsigned long long>(o.seed));
  std::fflush(stdout);  // before any test can crash: the seed replays the failure
  return RUN_ALL_TESTS();
}
