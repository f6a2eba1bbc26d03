// The loop's clock as an interface (STYLE.md, ros2_control): the monotonic clock in service, and a
// virtual clock that runs the same loop as fast as it computes, so a whole session is reproducible
// from its inputs (same inputs, same stored results).
#pragma once

#include <string>

#include "daemon/store/records.h"

namespace vt::daemon {

class Clock {
 public:
  virtual ~Clock() = default;
  // Seconds on this clock: monotonic, never going back.
  virtual double Now() = 0;
  // Returns once Now() >= deadline_s (at once when it already is).
  virtual void SleepUntil(double deadline_s) = 0;
  virtual ClockKind kind() const = 0;
};

// CLOCK_MONOTONIC, sleeping with clock_nanosleep to absolute deadlines.
class MonotonicClock : public Clock {
 public:
  double Now() override;
  void SleepUntil(double deadline_s) override;
  ClockKind kind() const override { return ClockKind::kMonotonic; }
};

// Simulated time: starts at `start_s` and moves only when slept; sleeping jumps to the deadline.
class VirtualClock : public Clock {
 public:
  explicit VirtualClock(double start_s = 0.0) : now_s_(start_s) {}
  double Now() override { return now_s_; }
  void SleepUntil(double deadline_s) override;
  ClockKind kind() const override { return ClockKind::kVirtual; }

 private:
  double now_s_;
};

// ISO-8601 (UTC) of the wall clock now for the monotonic clock; for the virtual clock, of its
// seconds from the epoch, so a session run twice on it stores the same text.
std::string Timestamp(ClockKind clock, double now_s);

}  // namespace vt::daemon
