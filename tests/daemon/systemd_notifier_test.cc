#include "daemon/core/systemd_notifier.h"

#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "test_support.h"

namespace vt::daemon {
namespace {

// Plays the service manager: a datagram socket in a temporary directory that NOTIFY_SOCKET
// names, and the messages it received.
class SystemdNotifierTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ClearEnvironment();
    dir_ = test::TempDir("notify_" + std::to_string(getpid()));
    socket_path_ = (dir_ / "notify").string();
    fd_ = socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
    ASSERT_GE(fd_, 0) << std::strerror(errno);
    sockaddr_un address{};
    address.sun_family = AF_UNIX;
    ASSERT_LT(socket_path_.size(), sizeof(address.sun_path));
    std::strncpy(address.sun_path, socket_path_.c_str(), sizeof(address.sun_path) - 1);
    ASSERT_EQ(bind(fd_, reinterpret_cast<const sockaddr*>(&address), sizeof(address)), 0)
        << std::strerror(errno);
  }
  void TearDown() override {
    ClearEnvironment();
    if (fd_ >= 0) close(fd_);
    std::error_code ignored;
    std::filesystem::remove_all(dir_, ignored);
  }

  static void ClearEnvironment() {
    unsetenv("NOTIFY_SOCKET");
    unsetenv("WATCHDOG_USEC");
    unsetenv("WATCHDOG_PID");
  }
  void PointNotifySocketHere() const { setenv("NOTIFY_SOCKET", socket_path_.c_str(), 1); }
  static void EnableWatchdog(const std::string& usec, pid_t pid) {
    setenv("WATCHDOG_USEC", usec.c_str(), 1);
    setenv("WATCHDOG_PID", std::to_string(pid).c_str(), 1);
  }

  // Every datagram received since the last call (sd_notify sends synchronously, so what was
  // sent is already queued).
  std::vector<std::string> Received() const {
    std::vector<std::string> messages;
    char buffer[4096];
    for (;;) {
      const ssize_t n = recv(fd_, buffer, sizeof(buffer), 0);
      if (n < 0) break;
      messages.emplace_back(buffer, static_cast<size_t>(n));
    }
    return messages;
  }

  std::filesystem::path dir_;
  std::string socket_path_;
  int fd_ = -1;
};

using Messages = std::vector<std::string>;

TEST_F(SystemdNotifierTest, DoesNothingWithoutNotifySocket) {
  EnableWatchdog("2000000", getpid());  // ignored: no service manager listens
  SystemdNotifier notifier;
  EXPECT_FALSE(notifier.enabled());
  EXPECT_FALSE(notifier.Ready());
  EXPECT_FALSE(notifier.Status("running"));
  EXPECT_FALSE(notifier.Stopping());
  EXPECT_EQ(notifier.WatchdogInterval(), 0.0);
  EXPECT_FALSE(notifier.MaybeKickWatchdog(1.0));
  EXPECT_TRUE(Received().empty());
}

TEST_F(SystemdNotifierTest, SendsReadyStatusAndStopping) {
  PointNotifySocketHere();
  SystemdNotifier notifier;
  EXPECT_TRUE(notifier.enabled());
  EXPECT_TRUE(notifier.Ready());
  EXPECT_TRUE(notifier.Status("exercise 2 of 3, repetition 4"));
  // A line break would start another assignment in the protocol; it becomes a space.
  EXPECT_TRUE(notifier.Status("sensor unplugged\nWATCHDOG=1"));
  EXPECT_TRUE(notifier.Stopping());
  EXPECT_EQ(Received(), (Messages{"READY=1", "STATUS=exercise 2 of 3, repetition 4",
                                  "STATUS=sensor unplugged WATCHDOG=1", "STOPPING=1"}));
  // The environment is left for the process's children and later notifiers.
  EXPECT_NE(std::getenv("NOTIFY_SOCKET"), nullptr);
}

TEST_F(SystemdNotifierTest, SendsReloadingWithTheMonotonicTime) {
  PointNotifySocketHere();
  SystemdNotifier notifier;
  EXPECT_TRUE(notifier.Reloading());
  const Messages received = Received();
  ASSERT_EQ(received.size(), 1u);
  EXPECT_EQ(received[0].rfind("RELOADING=1\nMONOTONIC_USEC=", 0), 0u) << received[0];
}

TEST_F(SystemdNotifierTest, KicksTheWatchdogAtHalfTheInterval) {
  PointNotifySocketHere();
  EnableWatchdog("2000000", getpid());  // WatchdogSec=2
  SystemdNotifier notifier;
  EXPECT_EQ(notifier.WatchdogInterval(), 2.0);

  EXPECT_TRUE(notifier.MaybeKickWatchdog(10.0));  // the first call kicks
  EXPECT_EQ(Received(), Messages{"WATCHDOG=1"});
  for (double t : {10.0, 10.5, 10.999}) {
    EXPECT_FALSE(notifier.MaybeKickWatchdog(t)) << t;
  }
  EXPECT_TRUE(Received().empty());
  EXPECT_TRUE(notifier.MaybeKickWatchdog(11.0));  // half of 2 s after the last kick
  EXPECT_FALSE(notifier.MaybeKickWatchdog(11.9));
  EXPECT_TRUE(notifier.MaybeKickWatchdog(12.5));  // late tick: kicks, and counts from here
  EXPECT_FALSE(notifier.MaybeKickWatchdog(13.4));
  EXPECT_TRUE(notifier.MaybeKickWatchdog(13.5));
  EXPECT_EQ(Received(), (Messages{"WATCHDOG=1", "WATCHDOG=1", "WATCHDOG=1"}));
  // A clock that went backwards kicks rather than waiting for it to catch up.
  EXPECT_TRUE(notifier.MaybeKickWatchdog(5.0));
  EXPECT_EQ(Received(), Messages{"WATCHDOG=1"});
}

TEST_F(SystemdNotifierTest, SendsNoWatchdogWhenItIsOff) {
  PointNotifySocketHere();
  SystemdNotifier notifier;
  EXPECT_EQ(notifier.WatchdogInterval(), 0.0);
  for (double t = 0.0; t < 100.0; t += 0.5) EXPECT_FALSE(notifier.MaybeKickWatchdog(t));
  EXPECT_TRUE(notifier.Ready());
  EXPECT_EQ(Received(), Messages{"READY=1"});
}

TEST_F(SystemdNotifierTest, SendsNoWatchdogMeantForAnotherProcess) {
  // WATCHDOG_PID names the process systemd started; a child that inherited it must not kick.
  PointNotifySocketHere();
  EnableWatchdog("2000000", getpid() + 1);
  SystemdNotifier notifier;
  EXPECT_EQ(notifier.WatchdogInterval(), 0.0);
  EXPECT_FALSE(notifier.MaybeKickWatchdog(1.0));
  EXPECT_TRUE(Received().empty());
}

}  // namespace
}  // namespace vt::daemon
