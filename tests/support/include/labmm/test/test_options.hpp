#pragma once
// Options every test binary takes after GoogleTest's own: `--cases N` scales the randomised
// tests (CI runs fewer cases than a soak) and `--seed N` picks their generator seed;
// `--seed random` draws one (CI's fuzz tests explore a new corpus each run) and the test main
// prints it, so any failure is replayed with `--seed <printed value>`.
#include <cstdint>

namespace labmm::test {

struct TestOptions {
  std::uint64_t cases = 0;  // 0: the test's own default
  std::uint64_t seed = 1;
};

// The options parsed by the test main.
const TestOptions& options();

// The case count to run: the command line's, or `default_cases` when none was given.
std::uint64_t case_count(std::uint64_t default_cases);

// The seed from the command line (default 1).
std::uint64_t seed();

// Called by the test main: removes the labmm options from argv. Returns false on bad input.
bool parse_options(int& argc, char** argv);

}  // namespace labmm::test
