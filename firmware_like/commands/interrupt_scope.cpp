#include "commands/interrupt_scope.hpp"

#include <signal.h>

#include <cstdio>

namespace labmm::firmware {

namespace {

volatile std::sig_atomic_t g_interrupt_signal = 0;

void on_interrupt_signal(int signo) {
  g_interrupt_signal = signo;
}

}  // namespace

InterruptScope::InterruptScope() {
  g_interrupt_signal = 0;
  struct sigaction sa {};
  sa.sa_handler = on_interrupt_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART: a blocking read or poll returns with EINTR
  ::sigaction(SIGINT, &sa, &old_int_);
  ::sigaction(SIGTERM, &sa, &old_term_);
}

InterruptScope::~InterruptScope() {
  ::sigaction(SIGINT, &old_int_, nullptr);
  ::sigaction(SIGTERM, &old_term_, nullptr);
}

bool InterruptScope::requested() {
  return g_interrupt_signal != 0;
}

int InterruptScope::signal_number() {
  return static_cast<int>(g_interrupt_signal);
}

const volatile std::sig_atomic_t* InterruptScope::flag() {
  return &g_interrupt_signal;
}

void InterruptScope::end_by_signal() {
  const int signo = static_cast<int>(g_interrupt_signal);
  if (signo == 0) return;
  std::fflush(nullptr);
  struct sigaction dfl {};
  dfl.sa_handler = SIG_DFL;
  sigemptyset(&dfl.sa_mask);
  ::sigaction(signo, &dfl, nullptr);
  sigset_t unblock;
  sigemptyset(&unblock);
  sigaddset(&unblock, signo);
  ::sigprocmask(SIG_UNBLOCK, &unblock, nullptr);
  ::raise(signo);
}

}  // namespace labmm::firmware
