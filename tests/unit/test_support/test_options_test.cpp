// The shared test main's options: `--seed random` draws a fresh seed per run (CI's fuzz tests),
// a number is taken as given, and anything else is refused.
#include <gtest/gtest.h>

#include <initializer_list>
#include <string>
#include <vector>

#include "labmm/test/test_options.hpp"

namespace {
// Parses `args` as a command line (after the program name); returns the seed.
std::uint64_t seed_from(std::initializer_list<const char*> args, bool& ok) {
  std::vector<std::string> words{"test"};
  for (const char* a : args) words.emplace_back(a);
  std::vector<char*> argv;
  for (auto& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  int argc = static_cast<int>(words.size());
  ok = labmm::test::parse_options(argc, argv.data());
  return labmm::test::seed();
}
}  // namespace

TEST(TestOptions, SeedRandomDrawsADifferentSeedEachTime) {
  bool ok = false;
  const std::uint64_t a = seed_from({"--seed", "random"}, ok);
  ASSERT_TRUE(ok);
  const std::uint64_t b = seed_from({"--seed", "random"}, ok);
  ASSERT_TRUE(ok);
  const std::uint64_t c = seed_from({"--seed", "random"}, ok);
  ASSERT_TRUE(ok);
  EXPECT_FALSE(a == b && b == c) << a;
  EXPECT_NE(a, 1U);
}

TEST(TestOptions, ANumberIsTakenAsGivenAndGarbageIsRefused) {
  bool ok = false;
  EXPECT_EQ(seed_from({"--seed", "12345", "--cases", "7"}, ok), 12345U);
  EXPECT_TRUE(ok);
  EXPECT_EQ(labmm::test::case_count(3), 7U);
  (void)seed_from({"--seed", "randomly"}, ok);
  EXPECT_FALSE(ok);
}
