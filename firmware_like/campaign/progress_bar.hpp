#pragma once
// The campaign's progress on stderr: trials done of the trials to run, the rate over this
// session, the ETA and the failures so far. On a terminal one line redrawn in place; otherwise
// (CI logs, a batch scheduler's output file) a plain line at most every `log_interval_s`.
#include <cstdint>
#include <cstdio>
#include <string>

namespace labmm::firmware::campaign {

class ProgressBar {
 public:
  ProgressBar(std::uint64_t total, std::uint64_t already_done, std::FILE* out,
              double log_interval_s = 10.0);
  // One more trial ended (failed: its child did not produce a result).
  void trial_done(bool failed, double now_s);
  // The final line (and a newline on a terminal).
  void finish(double now_s);

  // "[#####.....]  37/100  12.3 trials/min  ETA 5m07s  1 failed" (no newline).
  std::string line(double now_s) const;

 private:
  void draw(double now_s, bool force);

  std::uint64_t total_;
  std::uint64_t done_ = 0;  // this session
  std::uint64_t already_done_;
  std::uint64_t failed_ = 0;
  std::FILE* out_;
  bool tty_;
  double start_s_ = -1.0;
  double last_draw_s_ = -1e9;
  double log_interval_s_;
};

// "1h02m", "5m07s", "42s".
std::string format_duration(double seconds);

}  // namespace labmm::firmware::campaign
