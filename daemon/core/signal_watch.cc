#include "daemon/core/signal_watch.h"

#include <sys/signalfd.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>
#include <utility>

namespace vt::daemon {
namespace {

sigset_t WatchedSignals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGHUP);
  sigaddset(&set, SIGUSR1);
  return set;
}

}  // namespace

Result<SignalWatch> SignalWatch::Create() {
  const sigset_t watched = WatchedSignals();
  sigset_t previous;
  // pthread_sigmask returns the error number instead of setting errno.
  if (const int error = pthread_sigmask(SIG_BLOCK, &watched, &previous); error != 0) {
    return Error{
        "", 0,
        std::string("cannot block SIGTERM, SIGINT, SIGHUP and SIGUSR1: ") + std::strerror(error)};
  }
  const int fd = signalfd(-1, &watched, SFD_NONBLOCK | SFD_CLOEXEC);
  if (fd < 0) {
    const int error = errno;
    pthread_sigmask(SIG_SETMASK, &previous, nullptr);
    return Error{"", 0, std::string("cannot open a signalfd: ") + std::strerror(error)};
  }
  return SignalWatch(fd, previous);
}

SignalWatch::SignalWatch(int fd, sigset_t previous_mask) : fd_(fd), previous_mask_(previous_mask) {}

SignalWatch::SignalWatch(SignalWatch&& other) noexcept
    : fd_(std::exchange(other.fd_, -1)), previous_mask_(other.previous_mask_) {}

SignalWatch& SignalWatch::operator=(SignalWatch&& other) noexcept {
  if (this != &other) {
    Release();
    fd_ = std::exchange(other.fd_, -1);
    previous_mask_ = other.previous_mask_;
  }
  return *this;
}

SignalWatch::~SignalWatch() { Release(); }

void SignalWatch::Release() {
  if (fd_ < 0) return;
  // Consume what is pending first: unblocking a pending SIGHUP would run its default action and
  // end the process.
  (void)Poll();
  close(fd_);
  fd_ = -1;
  pthread_sigmask(SIG_SETMASK, &previous_mask_, nullptr);
}

PendingSignals SignalWatch::Poll() {
  PendingSignals pending;
  if (fd_ < 0) return pending;
  signalfd_siginfo info;
  for (;;) {
    const ssize_t n = read(fd_, &info, sizeof(info));
    if (n < 0 && errno == EINTR) continue;
    // EAGAIN: nothing more pending. A short read cannot happen with a buffer of one record.
    if (n != static_cast<ssize_t>(sizeof(info))) break;
    const int number = static_cast<int>(info.ssi_signo);
    if (number == SIGHUP) {
      pending.reload = true;
    } else if (number == SIGUSR1) {
      pending.report_timings = true;
    } else if (number == SIGTERM || number == SIGINT) {
      pending.terminate = true;
      pending.terminate_signal = number;
    }
  }
  return pending;
}

}  // namespace vt::daemon
