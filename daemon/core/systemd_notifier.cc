#include "daemon/core/systemd_notifier.h"

#include <systemd/sd-daemon.h>

#include <cstdint>
#include <cstdlib>
#include <ctime>
#include <string>

namespace vt::daemon {

SystemdNotifier::SystemdNotifier() {
  const char* socket = std::getenv("NOTIFY_SOCKET");
  enabled_ = socket != nullptr && socket[0] != '\0';
  uint64_t usec = 0;
  // > 0: enabled for this process. 0: off, or WATCHDOG_PID is another process's. < 0: the
  // variables do not parse, which systemd never sets; treat it as off.
  if (enabled_ && sd_watchdog_enabled(/*unset_environment=*/0, &usec) > 0 && usec > 0) {
    watchdog_interval_s_ = static_cast<double>(usec) / 1e6;
  }
}

bool SystemdNotifier::Send(const char* message) {
  if (!enabled_) return false;
  return sd_notify(/*unset_environment=*/0, message) > 0;
}

bool SystemdNotifier::Ready() { return Send("READY=1"); }

bool SystemdNotifier::Status(std::string_view text) {
  std::string message = "STATUS=";
  for (char c : text) message += (c == '\n' || c == '\r') ? ' ' : c;
  return Send(message.c_str());
}

bool SystemdNotifier::Reloading() {
  // systemd 253's Type=notify-reload wants the monotonic time with RELOADING=1; older managers
  // ignore the extra field.
  timespec now{};
  clock_gettime(CLOCK_MONOTONIC, &now);
  const uint64_t usec =
      static_cast<uint64_t>(now.tv_sec) * 1000000u + static_cast<uint64_t>(now.tv_nsec) / 1000u;
  const std::string message = "RELOADING=1\nMONOTONIC_USEC=" + std::to_string(usec);
  return Send(message.c_str());
}

bool SystemdNotifier::Stopping() { return Send("STOPPING=1"); }

bool SystemdNotifier::MaybeKickWatchdog(double now_s) {
  if (watchdog_interval_s_ <= 0.0) return false;
  // Half the interval, as sd_watchdog_enabled(3) advises, leaves a whole half for a slow tick.
  if (last_kick_s_ && now_s >= *last_kick_s_ && now_s - *last_kick_s_ < watchdog_interval_s_ / 2) {
    return false;
  }
  last_kick_s_ = now_s;
  return Send("WATCHDOG=1");
}

}  // namespace vt::daemon
