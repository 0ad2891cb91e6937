#pragma once
// The checks every sub-command's numeric options pass (docs/ARCHITECTURE.md, conventions: "every
// number is range-checked"). CLI11's own Range, PositiveNumber and NonNegativeNumber let NaN
// through (every comparison with NaN is false), and an unsigned option takes "-1" as 2^64 - 1;
// these validators look at the text before CLI11 converts it. A failure is a CLI11
// ValidationError, whose message starts with the option's name; the command exits 2.
#include <CLI/CLI.hpp>

#include <cstdint>
#include <optional>
#include <string>

namespace labmm::firmware::option_checks {

// Simulated seconds of one `labmm sim` trial (also a campaign's --duration): a simulated day, far
// beyond any scenario (about a minute), still a bound.
inline constexpr double kMaxSimDurationS = 86400.0;

// A finite number within [lo, hi].
CLI::Validator finite_in(double lo, double hi);
// A finite number within (lo, hi]: positive durations, accelerations, resolutions.
CLI::Validator finite_above(double lo, double hi);
// A whole number within [lo, hi], written as decimal digits only (no sign, no exponent, no
// fraction), so that nothing wraps and nothing is rounded.
CLI::Validator whole_in(std::uint64_t lo, std::uint64_t hi);

// The parsers behind the validators (the unit test checks them directly): the value, or nothing
// with `why` saying what is wrong ("nan is not a finite number", ...).
std::optional<double> parse_finite(const std::string& text, std::string& why);
std::optional<std::uint64_t> parse_whole(const std::string& text, std::string& why);

}  // namespace labmm::firmware::option_checks
