// core/signal_guard: the handler records the signal instead of stopping the process; guards
// nest, restore what was there, and hand a caught signal to the handler before when asked.
#include <gtest/gtest.h>

#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>

#include "core/signal_guard.hpp"

namespace af {
namespace {

volatile std::sig_atomic_t g_previous = 0;
extern "C" void previous_handler(int sig) {
  g_previous = sig;
}

void install(int sig, void (*handler)(int)) {
  struct sigaction sa {};
  sa.sa_handler = handler;
  sigemptyset(&sa.sa_mask);
  ::sigaction(sig, &sa, nullptr);
}

void (*current(int sig))(int) {
  struct sigaction sa {};
  ::sigaction(sig, nullptr, &sa);
  return sa.sa_handler;
}

TEST(SignalGuard, RecordsTheSignalAndRestoresTheHandlerBefore) {
  install(SIGINT, previous_handler);
  g_previous = 0;
  {
    const SignalGuard guard;
    EXPECT_EQ(guard.signal(), 0);
    ::raise(SIGTERM);
    EXPECT_EQ(guard.signal(), SIGTERM);  // the process lives on
    ::raise(SIGTERM);  // the same request again at once (timeout: the process, then its group)
    EXPECT_EQ(guard.signal(), SIGTERM) << "one request delivered twice is one request";
    EXPECT_TRUE(stop_requested());
    EXPECT_NE(current(SIGINT), previous_handler);
  }
  EXPECT_EQ(current(SIGINT), previous_handler);
  EXPECT_EQ(g_previous, 0) << "not forwarded by default";
  install(SIGINT, SIG_DFL);
}

// A second signal over kSameRequestMs after the first stops the process at once, as killed by
// it, but never inside a critical section (a checkpoint being written): there it waits for the
// section's end, and what the section did is done.
TEST(SignalGuardDeathTest, ALaterSecondSignalStopsAtOnceButWaitsForACriticalSection) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(
      {
        const SignalGuard guard;
        ::raise(SIGINT);
        ::usleep(1000 * (kSameRequestMs + 100));
        ::raise(SIGINT);
        std::_Exit(0);  // not reached
      },
      ::testing::KilledBySignal(SIGINT), "");
  EXPECT_EXIT(
      {
        const SignalGuard guard;
        ::raise(SIGTERM);
        ::usleep(1000 * (kSameRequestMs + 100));
        {
          const SignalCriticalSection writing;
          ::raise(SIGTERM);
          std::fprintf(stderr, "the section ran to its end\n");
        }
        std::_Exit(0);  // not reached: the kill comes as the section ends
      },
      ::testing::KilledBySignal(SIGTERM), "the section ran to its end");
}

TEST(SignalGuard, AnInnerGuardStartsCleanAndForwardsToTheOuterOne) {
  const SignalGuard outer;
  {
    const SignalGuard inner(
        {.second_signal_kills = false, .keep_ignored = true, .forward_on_exit = true});
    ::raise(SIGINT);
    ::usleep(1000 * (kSameRequestMs + 100));
    ::raise(SIGINT);  // second_signal_kills = false: a later second signal is still caught
    EXPECT_EQ(inner.signal(), SIGINT);
  }
  EXPECT_EQ(outer.signal(), SIGINT) << "the outer guard (the run loop) learns of it";
}

TEST(SignalGuard, WithoutForwardingTheOuterGuardKeepsWhatItHad) {
  const SignalGuard outer;
  {
    const SignalGuard inner;
    ::raise(SIGTERM);
    EXPECT_EQ(inner.signal(), SIGTERM);
  }
  EXPECT_EQ(outer.signal(), 0);
}

TEST(SignalGuard, ForwardsToAForeignHandlerAndKeepsIgnoredSignalsIgnored) {
  install(SIGTERM, previous_handler);
  install(SIGINT, SIG_IGN);
  g_previous = 0;
  {
    const SignalGuard guard(
        {.second_signal_kills = false, .keep_ignored = true, .forward_on_exit = true});
    EXPECT_EQ(current(SIGINT), SIG_IGN);
    ::raise(SIGINT);
    EXPECT_EQ(guard.signal(), 0);
    ::raise(SIGTERM);
    EXPECT_EQ(g_previous, 0) << "only on the way out";
  }
  EXPECT_EQ(g_previous, SIGTERM);
  EXPECT_EQ(current(SIGTERM), previous_handler);
  install(SIGTERM, SIG_DFL);
  install(SIGINT, SIG_DFL);
}

TEST(SignalGuard, NamesTheSignals) {
  EXPECT_STREQ(signal_name(SIGINT), "SIGINT");
  EXPECT_STREQ(signal_name(SIGTERM), "SIGTERM");
  EXPECT_STREQ(signal_name(SIGHUP), "signal");
}

}  // namespace
}  // namespace af
