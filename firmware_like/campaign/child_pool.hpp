#pragma once
// ChildPool: up to J child processes at once, each with its stdout and stderr on pipes, no shell
// in between: fork + execv of a program, or fork alone with a function run in the child (the
// fork server: the child is a copy of the already-loaded, already-warmed campaign, so it skips
// the dynamic loader and every per-process initialisation). The campaign is single-threaded:
// it polls all pipes, and each finished child comes back as one ChildResult. Children run in
// their own process group with PR_SET_PDEATHSIG, so a Ctrl-C reaches the campaign (which then
// ends them) and a killed campaign does not leave orphans running.
#include <sys/types.h>

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace labmm::firmware::campaign {

struct ChildResult {
  std::uint64_t tag = 0;  // the caller's identifier (the trial index)
  bool spawned = true;    // false: fork/exec failed (reason in `failure`)
  bool exited = false;    // normal exit (exit_code valid)
  int exit_code = -1;
  int signal = 0;  // the signal that ended it (when !exited)
  bool timed_out = false;
  std::string out;       // all of stdout (up to kMaxStdoutBytes)
  std::string err_tail;  // the last kErrTailBytes of stderr
  std::string failure;   // exec failure text
  double wall_time_s = 0.0;
  // The child's peak resident set (ru_maxrss from wait4: the largest of it and its reaped
  // descendants), in MiB; 0 when unknown. A forked child counts the pages it shares with the
  // campaign, so this is an upper bound of what the trial adds.
  double peak_rss_mb = 0.0;

  bool success() const { return spawned && exited && exit_code == 0 && !timed_out; }
  // "exit code 1", "killed by signal 6 (Aborted)", "timed out after 600 s", ...
  std::string describe() const;
};

class ChildPool {
 public:
  static constexpr std::size_t kMaxStdoutBytes = 64u << 20;
  static constexpr std::size_t kErrTailBytes = 2048;

  ChildPool(std::size_t slots, double timeout_s);
  ~ChildPool();  // ends (SIGKILL) and reaps every child still running
  ChildPool(const ChildPool&) = delete;
  ChildPool& operator=(const ChildPool&) = delete;

  bool has_free_slot() const { return running_.size() < slots_; }
  std::size_t running() const { return running_.size(); }

  // Starts argv[0] (a path) with argv. A start that fails is reported by the next wait().
  void start(std::uint64_t tag, const std::vector<std::string>& argv);

  // Forks without exec: the child runs `body` with stdin on /dev/null and stdout/stderr on the
  // pool's pipes, every other descriptor closed and SIGINT/SIGTERM back to their defaults, then
  // flushes stdio and _exit()s with body's return value (1 if it throws): no atexit handlers
  // and no static destructors of the parent's copy run. The caller must be single-threaded
  // (only the forking thread exists in the child: see process_thread_count()).
  void start_forked(std::uint64_t tag, const std::function<int()>& body);

  // Waits up to timeout_ms for children to finish; returns those that did (possibly none).
  // Returns early (empty) when a signal interrupts the wait.
  std::vector<ChildResult> wait(int timeout_ms);

  // SIGTERM to every running child's group, then SIGKILL after grace_s; reaps them all.
  void terminate_all(double grace_s);

 private:
  struct Running {
    std::uint64_t tag = 0;
    pid_t pid = -1;
    int out_fd = -1;
    int err_fd = -1;
    double start_s = 0.0;
    bool reaped = false;
    int status = 0;
    long max_rss_kb = 0;
    bool timed_out = false;
    ChildResult result;
  };
  // Pipes for stdout and stderr (the campaign's ends non-blocking); false: failure recorded.
  bool open_pipes(std::uint64_t tag, int out_pipe[2], int err_pipe[2]);
  // The child's side before it runs anything: process group, death signal, stdin/out/err.
  static void become_child(pid_t parent, int out_fd, int err_fd);
  void track(std::uint64_t tag, pid_t pid, int out_fd, int err_fd);
  static void drain(int& fd, std::string& into, std::size_t cap, bool keep_tail);
  void reap(Running& r, bool block);

  std::size_t slots_;
  double timeout_s_;
  std::vector<Running> running_;
  std::vector<ChildResult> spawn_failures_;
};

// Threads of this process (/proc/self/task); 0 if it cannot be read. A fork server needs 1.
std::size_t process_thread_count();

// This process's own peak resident set (getrusage RUSAGE_SELF), MiB: the campaign's share of a
// batch task's memory, beside its children's.
double self_peak_rss_mb();

// Seconds on CLOCK_MONOTONIC (the campaign's own clock for rates and timeouts).
double monotonic_s();

}  // namespace labmm::firmware::campaign
