#pragma once
// run_process: runs a program to its end and hands back what it printed, the way a shell's
// `$(...)` would but without a shell (argv as given, the program found on PATH): the client
// tools of a batch scheduler (sbatch, scontrol, squeue, scancel) are driven through it. stdin is
// /dev/null; stdout and stderr are read on pipes while it runs (no deadlock on a full pipe); a
// program still running after the timeout is killed (SIGKILL) and reported as timed out.
#include <string>
#include <vector>

namespace labmm::drivers::linux {

struct ProcessOutput {
  bool started = false;  // false: it could not be run (the reason in `error`)
  bool exited = false;   // a normal exit (exit_code valid)
  int exit_code = -1;
  int signal = 0;  // the signal that ended it (when !exited)
  bool timed_out = false;
  std::string out;
  std::string err;
  std::string error;

  bool ok() const { return started && exited && exit_code == 0 && !timed_out; }
  // "exit code 1: <stderr>", "killed by signal 9", "timed out after 30 s", "cannot run ...".
  std::string describe() const;
};

ProcessOutput run_process(const std::vector<std::string>& argv, double timeout_s);

}  // namespace labmm::drivers::linux
