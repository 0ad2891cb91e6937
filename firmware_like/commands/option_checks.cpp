#include "commands/option_checks.hpp"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace labmm::firmware::option_checks {

namespace {

std::string show(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

std::string in_quotes(const std::string& text) {
  return "'" + text + "'";
}

}  // namespace

std::optional<double> parse_finite(const std::string& text, std::string& why) {
  if (text.empty()) {
    why = "an empty value is not a number";
    return std::nullopt;
  }
  if (std::isspace(static_cast<unsigned char>(text.front())) != 0) {
    why = in_quotes(text) + " is not a number";  // strtod would skip the blanks
    return std::nullopt;
  }
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0') {
    why = in_quotes(text) + " is not a number";
    return std::nullopt;
  }
  if (!std::isfinite(v)) {
    why = in_quotes(text) + " is not a finite number";
    return std::nullopt;
  }
  return v;
}

std::optional<std::uint64_t> parse_whole(const std::string& text, std::string& why) {
  if (text.empty()) {
    why = "an empty value is not a whole number";
    return std::nullopt;
  }
  std::uint64_t v = 0;
  for (const char c : text) {
    if (c < '0' || c > '9') {
      why = in_quotes(text) + " is not a whole number (decimal digits only, no sign)";
      return std::nullopt;
    }
    const auto digit = static_cast<std::uint64_t>(c - '0');
    if (v > (UINT64_MAX - digit) / 10) {
      why = in_quotes(text) + " is larger than 2^64 - 1";
      return std::nullopt;
    }
    v = v * 10 + digit;
  }
  return v;
}

CLI::Validator finite_in(double lo, double hi) {
  const std::string range = "[" + show(lo) + ", " + show(hi) + "]";
  return CLI::Validator(
      [lo, hi, range](std::string& text) -> std::string {
        std::string why;
        const auto v = parse_finite(text, why);
        if (!v) return why;
        if (*v < lo || *v > hi) return in_quotes(text) + " is outside " + range;
        return "";
      },
      "FINITE in " + range, "finite_in");
}

CLI::Validator finite_above(double lo, double hi) {
  const std::string range = "(" + show(lo) + ", " + show(hi) + "]";
  return CLI::Validator(
      [lo, hi, range](std::string& text) -> std::string {
        std::string why;
        const auto v = parse_finite(text, why);
        if (!v) return why;
        if (!(*v > lo) || *v > hi) return in_quotes(text) + " is outside " + range;
        return "";
      },
      "FINITE in " + range, "finite_above");
}

CLI::Validator whole_in(std::uint64_t lo, std::uint64_t hi) {
  const std::string range = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  return CLI::Validator(
      [lo, hi, range](std::string& text) -> std::string {
        std::string why;
        const auto v = parse_whole(text, why);
        if (!v) return why;
        if (*v < lo || *v > hi) return in_quotes(text) + " is outside " + range;
        return "";
      },
      "WHOLE in " + range, "whole_in");
}

}  // namespace labmm::firmware::option_checks
