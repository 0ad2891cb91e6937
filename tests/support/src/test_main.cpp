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
  const int rc = RUN_ALL_TESTS();
  // A skip must never read as a pass: this line makes CTest report the binary as skipped (its
  // SKIP_REGULAR_EXPRESSION). A failure wins over a skip, so it is printed only without one.
  const ::testing::UnitTest& unit = *::testing::UnitTest::GetInstance();
  if (rc == 0 && unit.failed_test_count() == 0 && unit.skipped_test_count() > 0) {
    std::printf("labmm test skipped: %d of %d tests:", unit.skipped_test_count(),
                unit.test_to_run_count());
    for (int i = 0; i < unit.total_test_suite_count(); ++i) {
      const ::testing::TestSuite& suite = *unit.GetTestSuite(i);
      for (int j = 0; j < suite.total_test_count(); ++j) {
        const ::testing::TestInfo& info = *suite.GetTestInfo(j);
        if (info.result() != nullptr && info.result()->Skipped()) {
          std::printf(" %s.%s", suite.name(), info.name());
        }
      }
    }
    std::printf("\n");
  }
  return rc;
}
