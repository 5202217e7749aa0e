#include "core/signal_guard.hpp"

#include <time.h>

#include <csignal>

namespace af {
namespace {

constexpr int kStopSignals[2] = {SIGINT, SIGTERM};
volatile std::sig_atomic_t g_caught = 0;
// The innermost guard's rule for a second signal (SignalGuardOptions::second_signal_kills).
volatile std::sig_atomic_t g_second_kills = 0;
// When the first signal arrived (CLOCK_MONOTONIC, ms), and how deep in critical sections the
// program is; a kill asked for inside one waits for its end.
volatile std::sig_atomic_t g_first_ms = 0;
volatile std::sig_atomic_t g_critical = 0;
volatile std::sig_atomic_t g_kill_pending = 0;

long now_ms() {
  timespec ts{};
  ::clock_gettime(CLOCK_MONOTONIC, &ts);  // async-signal-safe
  return static_cast<long>(ts.tv_sec) * 1000L + ts.tv_nsec / 1000000L;
}

// The default action of `sig` now: the process ends as killed by it.
void die_of(int sig) {
  struct sigaction sa {};
  sa.sa_handler = SIG_DFL;
  sigemptyset(&sa.sa_mask);
  ::sigaction(sig, &sa, nullptr);
  ::raise(sig);  // blocked inside the handler: delivered as it returns
}

extern "C" void on_stop_signal(int sig) {
  if (g_caught == 0) {
    g_caught = sig;
    // Only the low bits: a difference of two readings within a day is all that is needed.
    g_first_ms = static_cast<std::sig_atomic_t>(now_ms() & 0x3FFFFFFF);
    return;
  }
  if (!g_second_kills) return;
  // coreutils `timeout` and a shell's kill of the job send the signal to the process and to its
  // group: the same request, twice within microseconds. Only a signal that comes later is a
  // second request.
  const long since = ((now_ms() & 0x3FFFFFFF) - g_first_ms + 0x40000000) & 0x3FFFFFFF;
  if (since < kSameRequestMs) return;
  if (g_critical > 0) {
    g_kill_pending = sig;
    return;
  }
  die_of(sig);
}

}  // namespace

SignalGuard::SignalGuard() : SignalGuard(SignalGuardOptions{}) {}

SignalGuard::SignalGuard(const SignalGuardOptions& options)
    : options_(options), outer_caught_(g_caught), outer_second_kills_(g_second_kills) {
  g_caught = 0;
  g_second_kills = options_.second_signal_kills ? 1 : 0;
  for (int i = 0; i < 2; ++i) {
    struct sigaction& old = old_[i];
    ::sigaction(kStopSignals[i], nullptr, &old);
    if (options_.keep_ignored && old.sa_handler == SIG_IGN) continue;
    struct sigaction sa {};
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    // Both stop signals blocked in the handler: one handler at a time reads and sets the state.
    for (const int s : kStopSignals) sigaddset(&sa.sa_mask, s);
    sa.sa_flags = 0;
    ::sigaction(kStopSignals[i], &sa, nullptr);
  }
}

SignalGuard::~SignalGuard() {
  const int caught = g_caught;
  g_caught = outer_caught_;
  g_second_kills = outer_second_kills_;
  for (int i = 0; i < 2; ++i) {
    const struct sigaction& old = old_[i];
    ::sigaction(kStopSignals[i], &old, nullptr);
    // An outer guard's handler is on_stop_signal itself: calling it hands the signal back to it.
    const bool is_function =
        old.sa_handler != SIG_DFL && old.sa_handler != SIG_IGN && !(old.sa_flags & SA_SIGINFO);
    if (options_.forward_on_exit && caught == kStopSignals[i] && is_function)
      old.sa_handler(kStopSignals[i]);
  }
}

int SignalGuard::signal() const {
  return g_caught;
}

bool stop_requested() {
  return g_caught != 0;
}

SignalCriticalSection::SignalCriticalSection() {
  g_critical = g_critical + 1;
}

SignalCriticalSection::~SignalCriticalSection() {
  g_critical = g_critical - 1;
  if (g_critical == 0 && g_kill_pending != 0) die_of(g_kill_pending);
}

const char* signal_name(int sig) {
  return sig == SIGINT ? "SIGINT" : sig == SIGTERM ? "SIGTERM" : "signal";
}

}  // namespace af
