#include "labmm/test/test_options.hpp"

#include <charconv>
#include <cstdio>
#include <cstring>
#include <string_view>

namespace labmm::test {
namespace {
TestOptions g_options;

bool parse_u64(const char* text, std::uint64_t& out) {
  const std::string_view s(text);
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc() && end == s.data() + s.size();
}
}  // namespace

const TestOptions& options() {
  return g_options;
}

std::uint64_t case_count(std::uint64_t default_cases) {
  return g_options.cases != 0 ? g_options.cases : default_cases;
}

std::uint64_t seed() {
  return g_options.seed;
}

bool parse_options(int& argc, char** argv) {
  int out = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg(argv[i]);
    std::uint64_t* target = nullptr;
    if (arg == "--cases") target = &g_options.cases;
    if (arg == "--seed") target = &g_options.seed;
    if (target == nullptr) {
      argv[out++] = argv[i];
      continue;
    }
    if (i + 1 >= argc || !parse_u64(argv[i + 1], *target)) {
      std::fprintf(stderr, "%s needs a whole number\n", argv[i]);
      return false;
    }
    ++i;
  }
  argc = out;
  argv[argc] = nullptr;
  return true;
}

}  // namespace labmm::test
