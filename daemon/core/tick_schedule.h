// The fixed-rate loop's timing policy (STYLE.md, ros2_control's sleeping policy): absolute
// deadlines one period apart; on an overrun, whole periods are skipped and counted rather than
// run late in a burst. A free function over a plain struct, so it is tested with made-up times.
#pragma once

#include <cstdint>

namespace vt::daemon {

struct TickSchedule {
  double period_s = 1.0 / 30;  // > 0
  // When the next tick is due, seconds on the loop's clock.
  double next_deadline_s = 0;
  // Periods skipped because a tick ran past the following deadline.
  int64_t skipped_periods = 0;
  // Ticks that overran (each may skip several periods).
  int64_t overruns = 0;
};

// A schedule whose first tick is due at `start_s`.
TickSchedule StartSchedule(double start_s, double rate_hz);

// After a tick that finished at `now_s`: moves next_deadline_s one period on; when `now_s` is
// already past that, on by as many whole periods as needed to be ahead of `now_s`, counting the
// skipped ones. Returns the number skipped by this call (0 normally).
int64_t AdvanceSchedule(TickSchedule* schedule, double now_s);

}  // namespace vt::daemon
