#include "core/signal_guard.hpp"

#include <csignal>

namespace af {
namespace {

constexpr int kStopSignals[2] = {SIGINT, SIGTERM};
volatile std::sig_atomic_t g_caught = 0;

extern "C" void on_stop_signal(int sig) {
  g_caught = sig;
}

}  // namespace

SignalGuard::SignalGuard() : SignalGuard(SignalGuardOptions{}) {}

SignalGuard::SignalGuard(const SignalGuardOptions& options)
    : options_(options), outer_caught_(g_caught) {
  g_caught = 0;
  for (int i = 0; i < 2; ++i) {
    struct sigaction& old = old_[i];
    ::sigaction(kStopSignals[i], nullptr, &old);
    if (options_.keep_ignored && old.sa_handler == SIG_IGN) continue;
    struct sigaction sa {};
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = options_.second_signal_kills ? SA_RESETHAND : 0;
    ::sigaction(kStopSignals[i], &sa, nullptr);
  }
}

SignalGuard::~SignalGuard() {
  const int caught = g_caught;
  g_caught = outer_caught_;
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

const char* signal_name(int sig) {
  return sig == SIGINT ? "SIGINT" : sig == SIGTERM ? "SIGTERM" : "signal";
}

}  // namespace af
