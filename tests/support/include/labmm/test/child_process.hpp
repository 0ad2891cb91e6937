#pragma once
// Child processes for the tests that drive the labmm binary end to end (campaign, run, ...):
// start one with its output in files, wait for it, read what it wrote. No shell in between, so
// arguments need no quoting and a test can signal the very process it started.
#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace labmm::test {

// The whole file ("" when it does not exist yet).
std::string read_text_file(const std::filesystem::path& path);

// Starts argv[0] (a path: no PATH search) with argv; its stdout and stderr go to `out` and
// `err` (created or truncated). Returns the child's pid (-1 when fork fails); a child whose
// exec fails exits 127.
pid_t spawn_process(const std::vector<std::string>& argv, const std::filesystem::path& out,
                    const std::filesystem::path& err);

// Waits for the child: its exit code, or -1 when a signal ended it.
int wait_process(pid_t pid);

struct ProcessResult {
  int exit_code = -1;
  std::string out;  // what it wrote to stdout
  std::string err;  // ... and to stderr
};

// spawn_process, wait_process, then reads both files.
ProcessResult run_process(const std::vector<std::string>& argv, const std::filesystem::path& out,
                          const std::filesystem::path& err);
// wait_process, then reads both files (for a child started with spawn_process).
ProcessResult finish_process(pid_t pid, const std::filesystem::path& out,
                             const std::filesystem::path& err);

// Polls `path` until it contains `text` or `timeout` passes (a child announcing it is ready, a
// log's first line). True when it did.
bool wait_for_text(const std::filesystem::path& path, std::string_view text,
                   std::chrono::milliseconds timeout);

}  // namespace labmm::test
