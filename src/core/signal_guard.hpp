#pragma once
// core/ may include the standard library and POSIX only. The one SIGINT/SIGTERM guard of the
// program: the run loop, the movie encoder and the sweep stop at a safe point on a signal
// instead of dying half way through a write.
#include <signal.h>

#include <exception>

namespace af {

// A second signal within this many milliseconds of the first is the same request delivered
// twice (coreutils `timeout` signals the process, then its group), not a second one.
inline constexpr long kSameRequestMs = 1000;

struct SignalGuardOptions {
  // A second signal (over kSameRequestMs after the first) takes the default action: it stops at
  // once, except inside a SignalCriticalSection, which it waits for. The run loop and the
  // sweep, whose first signal already asked for a clean stop, take it.
  bool second_signal_kills = true;
  // A signal ignored before the guard (a background job's SIGINT) stays ignored.
  bool keep_ignored = false;
  // On the way out, a signal caught is given to the handler that was there before (the run
  // loop's, which checkpoints on it, when the movies are encoded inside a run).
  bool forward_on_exit = false;
};

// Installs a handler of SIGINT and SIGTERM for the life of the object; the handler only records
// the signal (signal()), the owner polls it and stops where its files are consistent. Guards
// nest: the inner one starts with no signal caught, and on the way out restores the outer one's
// handlers and what it had caught.
class SignalGuard {
 public:
  SignalGuard();
  explicit SignalGuard(const SignalGuardOptions& options);
  ~SignalGuard();
  SignalGuard(const SignalGuard&) = delete;
  SignalGuard& operator=(const SignalGuard&) = delete;

  // SIGINT or SIGTERM when one arrived since the guard was made, else 0.
  int signal() const;

 private:
  SignalGuardOptions options_;
  int outer_caught_ = 0;
  int outer_second_kills_ = 0;
  struct sigaction old_[2]{};  // SIGINT's and SIGTERM's handlers before the guard
};

// Whether a stop signal has arrived under the innermost guard: what a long computation inside
// a step (the gas sub-steps) polls, to stop within a bounded time.
bool stop_requested();

// While one lives, a second signal that would stop the program at once waits for its end: a
// checkpoint being written is never cut half way.
class SignalCriticalSection {
 public:
  SignalCriticalSection();
  ~SignalCriticalSection();
  SignalCriticalSection(const SignalCriticalSection&) = delete;
  SignalCriticalSection& operator=(const SignalCriticalSection&) = delete;
};

// A step given up because a stop signal arrived inside it (the gas sub-steps of an update past
// kInterruptibleSubsteps): the simulation's state is then half a step and must not be written.
class StepInterrupted : public std::exception {
 public:
  const char* what() const noexcept override { return "a stop signal arrived inside a step"; }
};

// "SIGINT", "SIGTERM" or "signal", for messages.
const char* signal_name(int sig);

}  // namespace af
