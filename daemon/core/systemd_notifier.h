// Tells systemd how the service is doing (Type=notify in systemd/vtherapistd.service): READY=1
// once the devices are open, STATUS= lines, the watchdog from the loop, STOPPING=1 on the way
// out. Every call is a no-op when the service manager did not ask for notifications
// (NOTIFY_SOCKET unset), so the daemon runs the same from a shell or a test.
#pragma once

#include <optional>
#include <string_view>

namespace vt::daemon {

class SystemdNotifier {
 public:
  // Reads NOTIFY_SOCKET and the watchdog settings (WATCHDOG_USEC, and WATCHDOG_PID, which must
  // name this process) from the environment, leaving it unchanged.
  SystemdNotifier();

  // Whether NOTIFY_SOCKET is set, i.e. whether the messages below go anywhere.
  bool enabled() const { return enabled_; }

  // The calls below return true when the message was sent, false when notification is off or
  // sending failed (which the loop ignores: systemd then restarts or times the service out).

  // "READY=1": start-up finished (devices opened, loop about to run).
  bool Ready();
  // "STATUS=<text>": one line for `systemctl status`; line breaks become spaces.
  bool Status(std::string_view text);
  // "RELOADING=1" with MONOTONIC_USEC: a reload (SIGHUP) began; call Ready() when it is done.
  bool Reloading();
  // "STOPPING=1": shutdown began.
  bool Stopping();

  // The watchdog interval systemd expects kicks within (WatchdogSec=), seconds; 0 when the
  // watchdog is off (no WATCHDOG_USEC, or WATCHDOG_PID names another process).
  double WatchdogInterval() const { return watchdog_interval_s_; }

  // Sends "WATCHDOG=1" when the watchdog is on and half the interval has passed since the last
  // kick (the first call always kicks); returns whether it sent. `now_s` is a monotonic time in
  // seconds from the loop; a time earlier than the last kick kicks again.
  bool MaybeKickWatchdog(double now_s);

 private:
  bool Send(const char* message);

  bool enabled_ = false;
  double watchdog_interval_s_ = 0.0;
  std::optional<double> last_kick_s_;
};

}  // namespace vt::daemon
