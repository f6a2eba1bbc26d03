#include "daemon/core/signal_watch.h"

#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>

#include <utility>

namespace vt::daemon {
namespace {

bool Blocked(int signal_number) {
  sigset_t current;
  pthread_sigmask(SIG_BLOCK, nullptr, &current);
  return sigismember(&current, signal_number) == 1;
}

bool Readable(int fd) {
  pollfd waiting{fd, POLLIN, 0};
  return poll(&waiting, 1, 0) == 1 && (waiting.revents & POLLIN) != 0;
}

TEST(SignalWatch, ReportsNothingWhenNoSignalArrived) {
  auto watch = SignalWatch::Create();
  ASSERT_TRUE(watch) << watch.error().Message();
  EXPECT_GE(watch->fd(), 0);
  EXPECT_FALSE(Readable(watch->fd()));
  EXPECT_FALSE(watch->Poll().any());
}

TEST(SignalWatch, ReceivesSighupAsReload) {
  auto watch = SignalWatch::Create();
  ASSERT_TRUE(watch) << watch.error().Message();
  ASSERT_EQ(raise(SIGHUP), 0);  // blocked, so pending instead of ending the test
  EXPECT_TRUE(Readable(watch->fd()));
  const PendingSignals pending = watch->Poll();
  EXPECT_TRUE(pending.reload);
  EXPECT_FALSE(pending.terminate);
  EXPECT_FALSE(watch->Poll().any()) << "a signal is reported once";
  EXPECT_FALSE(Readable(watch->fd()));
}

TEST(SignalWatch, ReceivesSigusr1AsReportTimings) {
  auto watch = SignalWatch::Create();
  ASSERT_TRUE(watch) << watch.error().Message();
  ASSERT_EQ(raise(SIGUSR1), 0);  // blocked, so pending instead of ending the test
  const PendingSignals pending = watch->Poll();
  EXPECT_TRUE(pending.report_timings);
  EXPECT_FALSE(pending.reload);
  EXPECT_FALSE(pending.terminate);
  EXPECT_FALSE(watch->Poll().any());
}

TEST(SignalWatch, ReceivesSigtermAndSigintAsTerminate) {
  auto watch = SignalWatch::Create();
  ASSERT_TRUE(watch) << watch.error().Message();
  ASSERT_EQ(raise(SIGTERM), 0);
  PendingSignals pending = watch->Poll();
  EXPECT_TRUE(pending.terminate);
  EXPECT_FALSE(pending.reload);
  EXPECT_EQ(pending.terminate_signal, SIGTERM);

  ASSERT_EQ(raise(SIGINT), 0);
  ASSERT_EQ(raise(SIGHUP), 0);
  pending = watch->Poll();
  EXPECT_TRUE(pending.terminate);
  EXPECT_TRUE(pending.reload);
  EXPECT_EQ(pending.terminate_signal, SIGINT);
}

TEST(SignalWatch, RestoresTheSignalMaskWhenDestroyed) {
  ASSERT_FALSE(Blocked(SIGTERM));
  {
    auto watch = SignalWatch::Create();
    ASSERT_TRUE(watch) << watch.error().Message();
    EXPECT_TRUE(Blocked(SIGTERM));
    EXPECT_TRUE(Blocked(SIGINT));
    EXPECT_TRUE(Blocked(SIGHUP));
    // Left pending at destruction: consumed, not delivered with its default action.
    ASSERT_EQ(raise(SIGHUP), 0);
  }
  EXPECT_FALSE(Blocked(SIGTERM));
  EXPECT_FALSE(Blocked(SIGINT));
  EXPECT_FALSE(Blocked(SIGHUP));
}

TEST(SignalWatch, MovedFromWatchPollsNothing) {
  auto watch = SignalWatch::Create();
  ASSERT_TRUE(watch) << watch.error().Message();
  SignalWatch moved = std::move(*watch);
  EXPECT_EQ(watch->fd(), -1);
  EXPECT_FALSE(watch->Poll().any());
  ASSERT_EQ(raise(SIGHUP), 0);
  EXPECT_TRUE(moved.Poll().reload);
}

}  // namespace
}  // namespace vt::daemon
