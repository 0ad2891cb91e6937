#include "labmm/test/test_options.hpp"

#include <charconv>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <random>
#include <string_view>

namespace labmm::test {
namespace {
TestOptions g_options;

// A seed for `--seed random`: the clock and the OS's entropy, mixed, so two runs started in the
// same nanosecond still differ. The test main prints it, so a failure can be replayed.
std::uint64_t random_seed() {
  std::random_device rd;
  const auto now = static_cast<std::uint64_t>(
      std::chrono::high_resolution_clock::now().time_since_epoch().count());
  std::uint64_t z = now ^ (static_cast<std::uint64_t>(rd()) << 32U) ^ rd();
  z = (z ^ (z >> 30U)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27U)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31U);
}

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
    if (target == &g_options.seed && i + 1 < argc && std::string_view(argv[i + 1]) == "random") {
      g_options.seed = random_seed();
      ++i;
      continue;
    }
    if (i + 1 >= argc || !parse_u64(argv[i + 1], *target)) {
      std::fprintf(stderr, "%s needs a whole number%s\n", argv[i],
                   target == &g_options.seed ? " or `random`" : "");
      return false;
    }
    ++i;
  }
  argc = out;
  argv[argc] = nullptr;
  return true;
}

}  // namespace labmm::test
