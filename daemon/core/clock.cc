#include "daemon/core/clock.h"

#include <cerrno>
#include <cmath>
#include <ctime>
#include <string>

namespace vt::daemon {

double MonotonicClock::Now() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

void MonotonicClock::SleepUntil(double deadline_s) {
  if (!std::isfinite(deadline_s)) return;
  timespec deadline{};
  deadline.tv_sec = static_cast<time_t>(std::floor(deadline_s));
  deadline.tv_nsec = static_cast<long>((deadline_s - std::floor(deadline_s)) * 1e9);
  // A signal (blocked in the service, but not in every caller) interrupts the sleep: go on
  // sleeping to the same absolute deadline.
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &deadline, nullptr) == EINTR) {
  }
}

std::string Timestamp(ClockKind clock, double now_s) {
  const std::time_t t = clock == ClockKind::kVirtual ? static_cast<std::time_t>(std::floor(now_s))
                                                     : std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%S+00:00", &tm);
  return text;
}

void VirtualClock::SleepUntil(double deadline_s) {
  if (deadline_s > now_s_) now_s_ = deadline_s;
}

}  // namespace vt::daemon
