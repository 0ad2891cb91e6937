// The numeric option validators: what they accept and refuse, and that a refusal through CLI11
// names the option. CLI11's own Range passes NaN and its unsigned conversion wraps "-1"; these
// cases are the ones that slipped through before.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "commands/option_checks.hpp"

namespace oc = labmm::firmware::option_checks;

namespace {

// Parses `args` with one option `--x` of type T checked by `v`; the error message or "".
template <class T>
std::string parse(const std::vector<std::string>& args, CLI::Validator v, T& value) {
  CLI::App app;
  app.add_option("--x", value)->check(v);
  std::vector<std::string> argv = {"t"};
  argv.insert(argv.end(), args.begin(), args.end());
  std::vector<char*> ptrs;
  for (auto& a : argv) ptrs.push_back(a.data());
  try {
    app.parse(static_cast<int>(ptrs.size()), ptrs.data());
  } catch (const CLI::ParseError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(OptionChecks, FiniteRefusesNanInfinityEmptyAndText) {
  for (const char* bad : {"nan", "NaN", "-nan", "inf", "-inf", "infinity", "1e999", "", "abc",
                          "1.5x", " 1", "1 ", "0x", "--"}) {
    std::string why;
    EXPECT_FALSE(oc::parse_finite(bad, why).has_value()) << "'" << bad << "'";
    EXPECT_FALSE(why.empty());
  }
  std::string why;
  EXPECT_DOUBLE_EQ(oc::parse_finite("-2.5e-3", why).value(), -2.5e-3);
  EXPECT_DOUBLE_EQ(oc::parse_finite("7", why).value(), 7.0);
}

TEST(OptionChecks, WholeRefusesSignsFractionsExponentsAndOverflow) {
  for (const char* bad : {"-1", "-0", "+1", "1.0", "1e3", "0x10", "", " 1", "18446744073709551616",
                          "99999999999999999999999", "nan"}) {
    std::string why;
    EXPECT_FALSE(oc::parse_whole(bad, why).has_value()) << "'" << bad << "'";
    EXPECT_FALSE(why.empty());
  }
  std::string why;
  EXPECT_EQ(oc::parse_whole("18446744073709551615", why).value(), UINT64_MAX);
  EXPECT_EQ(oc::parse_whole("0", why).value(), 0U);
}

TEST(OptionChecks, ThroughCli11TheErrorNamesTheOption) {
  double d = 0.0;
  for (const char* bad : {"nan", "inf", "-1", "1e300", ""}) {
    const std::string e = parse<double>({"--x", bad}, oc::finite_in(0.0, 10.0), d);
    EXPECT_EQ(e.rfind("--x", 0), 0U) << "'" << bad << "': " << e;
  }
  EXPECT_EQ(parse<double>({"--x", "10"}, oc::finite_in(0.0, 10.0), d), "");
  EXPECT_DOUBLE_EQ(d, 10.0);
  // (lo, hi]: the lower bound itself is refused.
  EXPECT_NE(parse<double>({"--x", "0"}, oc::finite_above(0.0, 10.0), d), "");
  EXPECT_EQ(parse<double>({"--x", "1e-300"}, oc::finite_above(0.0, 10.0), d), "");

  std::uint64_t u = 5;
  for (const char* bad : {"-1", "2.5", "18446744073709551616", "0", "1001", ""}) {
    const std::string e = parse<std::uint64_t>({"--x", bad}, oc::whole_in(1, 1000), u);
    EXPECT_EQ(e.rfind("--x", 0), 0U) << "'" << bad << "': " << e;
  }
  EXPECT_EQ(u, 5U);  // nothing was stored
  EXPECT_EQ(parse<std::uint64_t>({"--x", "1000"}, oc::whole_in(1, 1000), u), "");
  EXPECT_EQ(u, 1000U);
}
