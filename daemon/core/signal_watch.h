// The service's signals as data instead of handlers: SIGTERM and SIGINT (stop), SIGHUP (reload)
// and SIGUSR1 (log the loop's timings and start them over) are blocked and read from a signalfd,
// so the loop polls them between ticks and never runs code in a signal handler.
#pragma once

#include <signal.h>

#include "base/result.h"

namespace vt::daemon {

// The signals that arrived since the last Poll.
struct PendingSignals {
  bool terminate = false;  // SIGTERM or SIGINT: end the session and stop
  bool reload = false;     // SIGHUP: re-read the configuration
  // SIGUSR1: log the loop's stage timings so far and start them over, so that a measurement can
  // leave out the start-up (scripts/appliance-real-clock).
  bool report_timings = false;
  // The last stop signal's number (SIGTERM or SIGINT), 0 when none, for the log.
  int terminate_signal = 0;

  bool any() const { return terminate || reload || report_timings; }
};

// Owns the signalfd. Move-only; a moved-from watch polls nothing.
class SignalWatch {
 public:
  // Blocks SIGTERM, SIGINT, SIGHUP and SIGUSR1 in the calling thread and opens a non-blocking
  // signalfd for them. Call it in main() before any thread starts: threads inherit the mask, and
  // one that did not block the signals would receive them with their default action (terminate).
  // The error says which call failed and why.
  static Result<SignalWatch> Create();

  SignalWatch(SignalWatch&& other) noexcept;
  SignalWatch& operator=(SignalWatch&& other) noexcept;
  SignalWatch(const SignalWatch&) = delete;
  SignalWatch& operator=(const SignalWatch&) = delete;
  // Reads and drops what is still pending, closes the fd and restores the calling thread's
  // previous signal mask.
  ~SignalWatch();

  // The signals pending now, consumed; never blocks.
  PendingSignals Poll();

  // The signalfd, readable (POLLIN) when a signal is pending, for poll(2) in the loop's wait;
  // -1 after a move. The watch keeps ownership.
  int fd() const { return fd_; }

 private:
  SignalWatch(int fd, sigset_t previous_mask);
  void Release();

  int fd_ = -1;
  sigset_t previous_mask_{};
};

}  // namespace vt::daemon
