#include "campaign/child_pool.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <exception>

namespace labmm::firmware::campaign {

std::size_t process_thread_count() {
  DIR* d = ::opendir("/proc/self/task");
  if (d == nullptr) return 0;
  std::size_t n = 0;
  while (const dirent* e = ::readdir(d)) {
    if (e->d_name[0] != '.') ++n;
  }
  ::closedir(d);
  return n;
}

double self_peak_rss_mb() {
  rusage usage{};
  if (::getrusage(RUSAGE_SELF, &usage) != 0) return 0.0;
  return static_cast<double>(usage.ru_maxrss) / 1024.0;
}

double monotonic_s() {
  timespec ts{};
  ::clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

std::string ChildResult::describe() const {
  if (!spawned) return "could not start: " + failure;
  if (timed_out) {
    return "timed out after " + std::to_string(static_cast<long>(std::lround(wall_time_s))) + " s";
  }
  if (exited) return "exit code " + std::to_string(exit_code);
  return "killed by signal " + std::to_string(signal) + " (" + ::strsignal(signal) + ")";
}

ChildPool::ChildPool(std::size_t slots, double timeout_s)
    : slots_(slots == 0 ? 1 : slots), timeout_s_(timeout_s) {}

ChildPool::~ChildPool() {
  terminate_all(0.0);
}

bool ChildPool::open_pipes(std::uint64_t tag, int out_pipe[2], int err_pipe[2]) {
  out_pipe[0] = out_pipe[1] = err_pipe[0] = err_pipe[1] = -1;
  if (::pipe2(out_pipe, O_CLOEXEC) == 0 && ::pipe2(err_pipe, O_CLOEXEC) == 0) return true;
  ChildResult fail;
  fail.tag = tag;
  fail.spawned = false;
  fail.failure = std::string("pipe: ") + std::strerror(errno);
  for (int fd : {out_pipe[0], out_pipe[1], err_pipe[0], err_pipe[1]}) {
    if (fd >= 0) ::close(fd);
  }
  spawn_failures_.push_back(fail);
  return false;
}

void ChildPool::become_child(pid_t parent, int out_fd, int err_fd) {
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() != parent) ::_exit(127);  // the campaign died before prctl took effect
  ::setpgid(0, 0);
  const int devnull = ::open("/dev/null", O_RDONLY);
  if (devnull >= 0) ::dup2(devnull, 0);
  ::dup2(out_fd, 1);
  ::dup2(err_fd, 2);
}

void ChildPool::track(std::uint64_t tag, pid_t pid, int out_fd, int err_fd) {
  ::setpgid(pid, pid);  // also from here, so the group exists before any kill below
  // Only the campaign's ends are non-blocking: the child writes to blocking pipes.
  ::fcntl(out_fd, F_SETFL, ::fcntl(out_fd, F_GETFL) | O_NONBLOCK);
  ::fcntl(err_fd, F_SETFL, ::fcntl(err_fd, F_GETFL) | O_NONBLOCK);
  Running r;
  r.tag = tag;
  r.pid = pid;
  r.out_fd = out_fd;
  r.err_fd = err_fd;
  r.start_s = monotonic_s();
  r.result.tag = tag;
  running_.push_back(std::move(r));
}

void ChildPool::start(std::uint64_t tag, const std::vector<std::string>& argv) {
  ChildResult fail;
  fail.tag = tag;
  fail.spawned = false;
  int out_pipe[2];
  int err_pipe[2];
  if (!open_pipes(tag, out_pipe, err_pipe)) return;
  // Everything the child needs is prepared before fork(): after it only async-signal-safe calls.
  std::vector<char*> args;
  args.reserve(argv.size() + 1);
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t parent = ::getpid();
  int exec_pipe[2] = {-1, -1};  // CLOEXEC: EOF on success, errno on failure
  if (::pipe2(exec_pipe, O_CLOEXEC) != 0) {
    fail.failure = std::string("pipe: ") + std::strerror(errno);
    for (int fd : {out_pipe[0], out_pipe[1], err_pipe[0], err_pipe[1]}) ::close(fd);
    spawn_failures_.push_back(fail);
    return;
  }
  const pid_t pid = ::fork();
  if (pid == 0) {
    become_child(parent, out_pipe[1], err_pipe[1]);
    ::execv(args[0], args.data());
    const int e = errno;
    [[maybe_unused]] const ssize_t n = ::write(exec_pipe[1], &e, sizeof e);
    ::_exit(127);
  }
  ::close(out_pipe[1]);
  ::close(err_pipe[1]);
  ::close(exec_pipe[1]);
  if (pid < 0) {
    fail.failure = std::string("fork: ") + std::strerror(errno);
    ::close(out_pipe[0]);
    ::close(err_pipe[0]);
    ::close(exec_pipe[0]);
    spawn_failures_.push_back(fail);
    return;
  }
  int exec_errno = 0;
  ssize_t n = 0;
  do {
    n = ::read(exec_pipe[0], &exec_errno, sizeof exec_errno);
  } while (n < 0 && errno == EINTR);
  ::close(exec_pipe[0]);
  if (n == static_cast<ssize_t>(sizeof exec_errno)) {
    fail.failure = argv[0] + ": " + std::strerror(exec_errno);
    ::close(out_pipe[0]);
    ::close(err_pipe[0]);
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    spawn_failures_.push_back(fail);
    return;
  }
  track(tag, pid, out_pipe[0], err_pipe[0]);
}

void ChildPool::start_forked(std::uint64_t tag, const std::function<int()>& body) {
  int out_pipe[2];
  int err_pipe[2];
  if (!open_pipes(tag, out_pipe, err_pipe)) return;
  const pid_t parent = ::getpid();
  // Whatever the campaign has buffered would otherwise be written a second time by the child.
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    become_child(parent, out_pipe[1], err_pipe[1]);
    // exec would have done these: the campaign's interrupt handlers only set a flag of the
    // campaign's, so the child must die of SIGTERM as a `labmm sim` would; and the campaign's
    // descriptors (the other children's pipes, trials.jsonl and its lock) are not the trial's.
    struct sigaction dfl {};
    dfl.sa_handler = SIG_DFL;
    sigemptyset(&dfl.sa_mask);
    ::sigaction(SIGINT, &dfl, nullptr);
    ::sigaction(SIGTERM, &dfl, nullptr);
    sigset_t none;
    sigemptyset(&none);
    ::sigprocmask(SIG_SETMASK, &none, nullptr);
    if (::close_range(3, ~0U, 0) != 0) {  // a kernel before 5.9
      for (long fd = 3, n = ::sysconf(_SC_OPEN_MAX); fd < n; ++fd) ::close(static_cast<int>(fd));
    }
    int code = 1;
    try {
      code = body();
    } catch (const std::exception& e) {
      std::fprintf(stderr, "labmm campaign: trial: %s\n", e.what());
    } catch (...) {
      std::fprintf(stderr, "labmm campaign: trial: unknown exception\n");
    }
    std::fflush(stdout);
    std::fflush(stderr);
    ::_exit(code);
  }
  ::close(out_pipe[1]);
  ::close(err_pipe[1]);
  if (pid < 0) {
    ChildResult fail;
    fail.tag = tag;
    fail.spawned = false;
    fail.failure = std::string("fork: ") + std::strerror(errno);
    ::close(out_pipe[0]);
    ::close(err_pipe[0]);
    spawn_failures_.push_back(fail);
    return;
  }
  track(tag, pid, out_pipe[0], err_pipe[0]);
}

void ChildPool::drain(int& fd, std::string& into, std::size_t cap, bool keep_tail) {
  char buf[65536];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n > 0) {
      into.append(buf, static_cast<std::size_t>(n));
      if (into.size() > cap) {
        if (keep_tail) {
          into.erase(0, into.size() - cap);
        } else {
          into.resize(cap);
        }
      }
      if (static_cast<std::size_t>(n) < sizeof buf) return;  // probably empty now; poll again
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && errno == EAGAIN) return;
    ::close(fd);  // EOF or error: this stream is done
    fd = -1;
    return;
  }
}

void ChildPool::reap(Running& r, bool block) {
  if (r.reaped) return;
  for (;;) {
    rusage usage{};
    const pid_t w = ::wait4(r.pid, &r.status, block ? 0 : WNOHANG, &usage);
    if (w == r.pid) {
      r.reaped = true;
      r.max_rss_kb = usage.ru_maxrss;
      return;
    }
    if (w < 0 && errno == EINTR) continue;
    if (w < 0) {  // ECHILD: nothing to wait for any more
      r.reaped = true;
      r.status = 0;
    }
    return;
  }
}

std::vector<ChildResult> ChildPool::wait(int timeout_ms) {
  std::vector<ChildResult> done;
  done.swap(spawn_failures_);
  if (!done.empty()) timeout_ms = 0;
  std::vector<pollfd> fds;
  for (const Running& r : running_) {
    if (r.out_fd >= 0) fds.push_back({r.out_fd, POLLIN, 0});
    if (r.err_fd >= 0) fds.push_back({r.err_fd, POLLIN, 0});
  }
  // Children whose pipes are closed but are still running are checked every 50 ms.
  const int wait_ms = fds.size() < 2 * running_.size() ? std::min(timeout_ms, 50) : timeout_ms;
  if (!fds.empty() || wait_ms > 0) {
    const int rc = ::poll(fds.data(), fds.size(), wait_ms);
    if (rc < 0 && errno == EINTR) return done;
  }
  const double now = monotonic_s();
  for (Running& r : running_) {
    for (const pollfd& p : fds) {
      if (p.revents == 0) continue;
      if (p.fd == r.out_fd) drain(r.out_fd, r.result.out, kMaxStdoutBytes, false);
      if (p.fd == r.err_fd) drain(r.err_fd, r.result.err_tail, kErrTailBytes, true);
    }
    if (!r.timed_out && timeout_s_ > 0.0 && now - r.start_s > timeout_s_) {
      r.timed_out = true;
      ::kill(-r.pid, SIGKILL);
    }
    if (r.out_fd < 0 && r.err_fd < 0) {
      reap(r, false);
    } else if (r.timed_out) {
      reap(r, true);  // killed: its pipes close as it dies
      for (int* fd : {&r.out_fd, &r.err_fd}) {
        if (*fd >= 0) {
          ::close(*fd);
          *fd = -1;
        }
      }
    }
  }
  for (auto it = running_.begin(); it != running_.end();) {
    if (!it->reaped) {
      ++it;
      continue;
    }
    ChildResult res = std::move(it->result);
    res.wall_time_s = now - it->start_s;
    res.timed_out = it->timed_out;
    res.peak_rss_mb = static_cast<double>(it->max_rss_kb) / 1024.0;
    if (WIFEXITED(it->status)) {
      res.exited = true;
      res.exit_code = WEXITSTATUS(it->status);
    } else if (WIFSIGNALED(it->status)) {
      res.signal = WTERMSIG(it->status);
    }
    done.push_back(std::move(res));
    it = running_.erase(it);
  }
  return done;
}

void ChildPool::terminate_all(double grace_s) {
  for (Running& r : running_) ::kill(-r.pid, grace_s > 0.0 ? SIGTERM : SIGKILL);
  const double until = monotonic_s() + grace_s;
  for (Running& r : running_) {
    while (grace_s > 0.0 && !r.reaped && monotonic_s() < until) {
      reap(r, false);
      if (!r.reaped) ::usleep(10'000);
    }
    if (!r.reaped) {
      ::kill(-r.pid, SIGKILL);
      reap(r, true);
    }
    for (int fd : {r.out_fd, r.err_fd}) {
      if (fd >= 0) ::close(fd);
    }
  }
  running_.clear();
}

}  // namespace labmm::firmware::campaign
