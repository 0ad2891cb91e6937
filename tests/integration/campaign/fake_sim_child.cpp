// A stand-in for `labmm sim --randomize --json --seed N`, so the campaign's pool, log, resume,
// shards and merge are tested without the simulation. It prints an INTERFACES.md §3 document
// that is a pure function of the seed (fake_sim_model.hpp, which the tests use for the expected
// figures), or misbehaves on purpose for seeds selected by modulus:
//   --refuse             exit 2 with a key named (bad input)
//   --hang-mod M         seed % M == 4: sleep far longer than any test timeout
//   --crash-mod M        seed % M == 2: abort() (killed by SIGABRT)
//   --fail-mod M         seed % M == 1: a message on stderr, exit 1
//   --garbage-mod M      seed % M == 3: text that is not JSON, exit 0
//   --sleep-ms T         sleep T ms before answering
//   --term-mod M         seed % M == 0: die of SIGTERM (as a batch scheduler ends a job)
//   --invocations FILE   append the seed to FILE (one line per run), to count what was run
// Options come before the sub-command `sim`; everything after it is what the campaign passes.
#include <fcntl.h>
#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>

#include "fake_sim_model.hpp"

int main(int argc, char** argv) {
  std::uint64_t hang = 0, crash = 0, fail = 0, garbage = 0, term = 0, seed = 0;
  long sleep_ms = 0;
  bool refuse = false, have_seed = false, randomize = false, json = false;
  std::string invocations;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto next = [&]() -> std::string { return i + 1 < argc ? argv[++i] : ""; };
    if (a == "--refuse")
      refuse = true;
    else if (a == "--hang-mod")
      hang = std::stoull(next());
    else if (a == "--crash-mod")
      crash = std::stoull(next());
    else if (a == "--fail-mod")
      fail = std::stoull(next());
    else if (a == "--garbage-mod")
      garbage = std::stoull(next());
    else if (a == "--term-mod")
      term = std::stoull(next());
    else if (a == "--sleep-ms")
      sleep_ms = std::stol(next());
    else if (a == "--invocations")
      invocations = next();
    else if (a == "--seed") {
      seed = std::stoull(next());
      have_seed = true;
    } else if (a == "--randomize")
      randomize = true;
    else if (a == "--json")
      json = true;
  }
  if (!have_seed || !randomize || !json) {
    std::fprintf(stderr, "fake sim: expected --randomize --json --seed N\n");
    return 2;
  }
  if (!invocations.empty()) {
    const std::string line = std::to_string(seed) + "\n";
    const int fd = ::open(invocations.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (fd >= 0) {
      [[maybe_unused]] const ssize_t n = ::write(fd, line.data(), line.size());
      ::close(fd);
    }
  }
  std::fprintf(stderr, "fake sim: seed %llu: progress on stderr\n",
               static_cast<unsigned long long>(seed));
  if (refuse) {
    std::fprintf(stderr, "scenario.objekt: unknown key\n");
    return 2;
  }
  if (sleep_ms > 0) std::this_thread::sleep_for(std::chrono::milliseconds(sleep_ms));
  if (term > 0 && seed % term == 0) std::raise(SIGTERM);
  switch (labmm::test::fake_behaviour(seed, hang, crash, fail, garbage)) {
    case labmm::test::FakeBehaviour::kHang:
      std::this_thread::sleep_for(std::chrono::seconds(600));
      return 0;
    case labmm::test::FakeBehaviour::kCrash: {
      const rlimit no_core{0, 0};  // a crash on purpose needs no core file
      ::setrlimit(RLIMIT_CORE, &no_core);
      std::abort();
    }
    case labmm::test::FakeBehaviour::kFail:
      std::fprintf(stderr, "fake sim: simulated internal error\n");
      return 1;
    case labmm::test::FakeBehaviour::kGarbage:
      std::printf("this is not json\n");
      return 0;
    case labmm::test::FakeBehaviour::kAnswer:
      break;
  }
  std::printf("%s\n", labmm::test::fake_result(seed).dump().c_str());
  return 0;
}
