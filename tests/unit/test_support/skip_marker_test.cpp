// The shared test main prints "labmm test skipped: …" when a test skipped and none failed, and
// CTest's SKIP_REGULAR_EXPRESSION turns that line into a skip. This binary runs itself on its
// disabled child tests to check the line appears exactly when it should.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <string>

namespace {

TEST(SkipMarkerChild, DISABLED_Skips) {
  GTEST_SKIP() << "skipped on purpose";
}
TEST(SkipMarkerChild, DISABLED_Fails) {
  FAIL() << "failed on purpose";
}
TEST(SkipMarkerChild, DISABLED_Passes) {
  SUCCEED();
}

struct ChildRun {
  int exit_code = -1;
  std::string output;
};

ChildRun run_children(const std::string& filter) {
  char exe[4096];
  const ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
  if (n <= 0) return {};
  exe[n] = '\0';
  const std::string cmd = std::string("'") + exe +
                          "' --gtest_also_run_disabled_tests --gtest_filter=" + filter + " 2>&1";
  ChildRun r;
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return r;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p) != nullptr) r.output += buf;
  const int status = pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

const char* const kMarker = "labmm test skipped: ";

TEST(SkipMarker, ASkipBesideAPassIsMarkedWithItsName) {
  const ChildRun r = run_children("SkipMarkerChild.DISABLED_Skips:SkipMarkerChild.DISABLED_Passes");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find(std::string(kMarker) + "1 of 2 tests: SkipMarkerChild.DISABLED_Skips"),
            std::string::npos)
      << r.output;
}

TEST(SkipMarker, AFailureWinsOverASkip) {
  const ChildRun r = run_children("SkipMarkerChild.DISABLED_Skips:SkipMarkerChild.DISABLED_Fails");
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output.find(kMarker), std::string::npos) << r.output;
}

TEST(SkipMarker, PassesAloneAreNotMarked) {
  const ChildRun r = run_children("SkipMarkerChild.DISABLED_Passes");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output.find(kMarker), std::string::npos) << r.output;
}

}  // namespace
