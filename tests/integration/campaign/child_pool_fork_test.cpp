// ChildPool::start_forked, the fork server's primitive, keeps the guarantees of the exec'd
// children: the body's exit code, stdout and stderr tail come back; a throwing body is a failed
// child with the message; the timeout kills; the child is in its own process group, has stdin on
// /dev/null, none of the parent's other descriptors, the default SIGTERM action (the parent's
// handler would only set a flag), and it does not write the parent's buffered stdout again.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "campaign/child_pool.hpp"

namespace {

namespace cp = labmm::firmware::campaign;

std::vector<cp::ChildResult> wait_all(cp::ChildPool& pool) {
  std::vector<cp::ChildResult> all;
  const double until = cp::monotonic_s() + 30.0;
  while (pool.running() > 0 && cp::monotonic_s() < until) {
    for (cp::ChildResult& r : pool.wait(100)) all.push_back(std::move(r));
  }
  for (cp::ChildResult& r : pool.wait(0)) all.push_back(std::move(r));
  return all;
}

cp::ChildResult run_one(const std::function<int()>& body, double timeout_s = 0.0) {
  cp::ChildPool pool(1, timeout_s);
  pool.start_forked(7, body);
  std::vector<cp::ChildResult> r = wait_all(pool);
  if (r.size() != 1) throw std::runtime_error("expected one result");
  return r.front();
}

volatile sig_atomic_t g_flag = 0;
void set_flag(int) {
  g_flag = 1;
}

}  // namespace

TEST(ChildPoolFork, ExitCodeStdoutAndStderrComeBack) {
  const cp::ChildResult r = run_one([] {
    std::printf("{\"answer\": 42}\n");  // buffered: the child must flush before _exit
    std::fprintf(stderr, "progress line\n");
    return 3;
  });
  EXPECT_EQ(r.tag, 7u);
  EXPECT_TRUE(r.spawned);
  EXPECT_TRUE(r.exited);
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_EQ(r.out, "{\"answer\": 42}\n");
  EXPECT_EQ(r.err_tail, "progress line\n");
  EXPECT_FALSE(r.success());
}

TEST(ChildPoolFork, AThrowingBodyIsExitCodeOneWithItsMessage) {
  const cp::ChildResult r = run_one([]() -> int { throw std::runtime_error("scenario broke"); });
  EXPECT_TRUE(r.exited);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err_tail.find("scenario broke"), std::string::npos) << r.err_tail;
}

TEST(ChildPoolFork, TheTimeoutKillsTheChild) {
  const double t0 = cp::monotonic_s();
  const cp::ChildResult r = run_one(
      [] {
        for (;;) ::pause();
        return 0;
      },
      0.3);
  EXPECT_TRUE(r.timed_out);
  EXPECT_FALSE(r.exited);
  EXPECT_EQ(r.signal, SIGKILL);
  EXPECT_LT(cp::monotonic_s() - t0, 10.0);
}

TEST(ChildPoolFork, TheChildIsIsolatedFromTheParentsState) {
  // A descriptor of the parent's without CLOEXEC (exec would not close it either) and a
  // SIGTERM handler of the parent's.
  char path[] = "/tmp/labmm_fork_fd_XXXXXX";
  const int fd = ::mkstemp(path);
  ASSERT_GE(fd, 0);
  struct sigaction sa {
  }, old{};
  sa.sa_handler = set_flag;
  sigemptyset(&sa.sa_mask);
  ::sigaction(SIGTERM, &sa, &old);
  const cp::ChildResult r = run_one([fd] {
    struct sigaction now {};
    ::sigaction(SIGTERM, nullptr, &now);
    struct stat in {
    }, null{};
    ::fstat(0, &in);
    ::stat("/dev/null", &null);
    std::printf("fd_closed=%d sigterm_default=%d own_group=%d stdin_null=%d\n",
                ::fcntl(fd, F_GETFD) < 0 ? 1 : 0, now.sa_handler == SIG_DFL ? 1 : 0,
                ::getpgrp() == ::getpid() ? 1 : 0,
                in.st_rdev == null.st_rdev && S_ISCHR(in.st_mode) ? 1 : 0);
    return 0;
  });
  ::sigaction(SIGTERM, &old, nullptr);
  ::close(fd);
  ::unlink(path);
  EXPECT_TRUE(r.success()) << r.describe() << r.err_tail;
  EXPECT_EQ(r.out, "fd_closed=1 sigterm_default=1 own_group=1 stdin_null=1\n");
}

TEST(ChildPoolFork, SigtermEndsAChildAtOnce) {
  // terminate_all() asks with SIGTERM first: a forked child must die of it, not sit in the
  // parent's inherited handler until the SIGKILL after the grace period.
  struct sigaction sa {
  }, old{};
  sa.sa_handler = set_flag;
  sigemptyset(&sa.sa_mask);
  ::sigaction(SIGTERM, &sa, &old);
  cp::ChildPool pool(1, 0.0);
  pool.start_forked(1, [] {
    for (;;) ::pause();
    return 0;
  });
  ::usleep(100'000);
  const double t0 = cp::monotonic_s();
  pool.terminate_all(20.0);
  const double took = cp::monotonic_s() - t0;
  ::sigaction(SIGTERM, &old, nullptr);
  EXPECT_LT(took, 10.0) << "the child ignored SIGTERM until the SIGKILL";
  EXPECT_EQ(pool.running(), 0u);
}

TEST(ChildPoolFork, TheParentsBufferedOutputIsNotTheChilds) {
  // Unflushed text in the parent's stdout buffer would be copied into the child's buffer by
  // fork() and written into the child's stdout pipe when the child flushes its result.
  std::fputs("[parent's unfinished line] ", stdout);
  const cp::ChildResult r = run_one([] {
    std::printf("child\n");
    return 0;
  });
  std::fputs("\n", stdout);
  EXPECT_TRUE(r.success());
  EXPECT_EQ(r.out, "child\n");
}

TEST(ChildPoolFork, ProcessThreadCountSeesThreads) {
  EXPECT_EQ(cp::process_thread_count(), 1u);  // gtest runs the tests on the main thread
}
