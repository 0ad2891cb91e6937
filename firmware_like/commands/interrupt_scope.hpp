#pragma once
// SIGINT and SIGTERM as a request to stop, for the commands that run long loops (sim, exec-demo,
// workspace, gripper): while an InterruptScope lives, either signal only sets a flag (all an
// async-signal-safe handler may do); the command's loop checks it, stops, writes what it has (a
// partial result, "interrupted": true), then ends by the same signal (end_by_signal), so that a
// shell, a batch scheduler or a campaign sees a process the signal ended, not a finished one. The
// previous handlers come back when the scope ends. One scope at a time in a process.
#include <csignal>

namespace labmm::firmware {

class InterruptScope {
 public:
  InterruptScope();
  ~InterruptScope();
  InterruptScope(const InterruptScope&) = delete;
  InterruptScope& operator=(const InterruptScope&) = delete;

  // True once a signal has arrived; signal_number() says which (0: none).
  static bool requested();
  static int signal_number();
  // The flag itself, for loops in other modules that take a `const volatile sig_atomic_t*`.
  static const volatile std::sig_atomic_t* flag();
  // When a signal has arrived: flushes stdio and dies of that signal (its default action). Does
  // nothing otherwise.
  static void end_by_signal();

 private:
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

}  // namespace labmm::firmware
