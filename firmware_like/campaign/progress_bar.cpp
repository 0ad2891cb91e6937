#include "campaign/progress_bar.hpp"

#include <unistd.h>

#include <cmath>

#include "campaign/child_pool.hpp"

namespace labmm::firmware::campaign {

std::string format_duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const auto s = static_cast<long long>(std::llround(seconds));
  char buf[48];
  if (s >= 3600) {
    std::snprintf(buf, sizeof buf, "%lldh%02lldm", s / 3600, (s / 60) % 60);
  } else if (s >= 60) {
    std::snprintf(buf, sizeof buf, "%lldm%02llds", s / 60, s % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%llds", s);
  }
  return buf;
}

ProgressBar::ProgressBar(std::uint64_t total, std::uint64_t already_done, std::FILE* out,
                         double log_interval_s)
    : total_(total),
      already_done_(already_done),
      out_(out),
      tty_(out != nullptr && ::isatty(::fileno(out)) == 1),
      start_s_(monotonic_s()),
      log_interval_s_(log_interval_s) {}

std::string ProgressBar::line(double now_s) const {
  constexpr int kCells = 30;
  const std::uint64_t done = already_done_ + done_;
  const double frac = total_ == 0 ? 1.0 : static_cast<double>(done) / static_cast<double>(total_);
  const int filled = static_cast<int>(frac * kCells);
  std::string bar = "campaign [";
  bar.append(static_cast<std::size_t>(filled), '#')
      .append(static_cast<std::size_t>(kCells - filled), '.')
      .append("]");
  const double elapsed = now_s - start_s_;
  const double rate_per_s = elapsed > 0.0 ? static_cast<double>(done_) / elapsed : 0.0;
  const std::uint64_t left = total_ > done ? total_ - done : 0;
  char buf[160];
  std::snprintf(
      buf, sizeof buf, " %llu/%llu  %.1f trials/min  ETA %s  %llu failed",
      static_cast<unsigned long long>(done), static_cast<unsigned long long>(total_),
      60.0 * rate_per_s,
      rate_per_s > 0.0 ? format_duration(static_cast<double>(left) / rate_per_s).c_str() : "?",
      static_cast<unsigned long long>(failed_));
  return bar.append(buf);
}

void ProgressBar::draw(double now_s, bool force) {
  if (out_ == nullptr) return;
  if (tty_) {
    std::fprintf(out_, "\r%s\033[K", line(now_s).c_str());
  } else if (force || now_s - last_draw_s_ >= log_interval_s_) {
    std::fprintf(out_, "%s\n", line(now_s).c_str());
    last_draw_s_ = now_s;
  }
  std::fflush(out_);
}

void ProgressBar::trial_done(bool failed, double now_s) {
  ++done_;
  if (failed) ++failed_;
  draw(now_s, false);
}

void ProgressBar::finish(double now_s) {
  draw(now_s, true);
  if (tty_ && out_ != nullptr) std::fputc('\n', out_);
}

}  // namespace labmm::firmware::campaign
