#include "daemon/core/tick_schedule.h"

#include <cmath>

namespace vt::daemon {

TickSchedule StartSchedule(double start_s, double rate_hz) {
  TickSchedule schedule;
  schedule.period_s = 1.0 / rate_hz;
  schedule.next_deadline_s = start_s;
  return schedule;
}

int64_t AdvanceSchedule(TickSchedule* s, double now_s) {
  s->next_deadline_s += s->period_s;
  if (!(now_s > s->next_deadline_s)) return 0;
  const auto skipped =
      static_cast<int64_t>(std::floor((now_s - s->next_deadline_s) / s->period_s)) + 1;
  s->next_deadline_s += static_cast<double>(skipped) * s->period_s;
  s->skipped_periods += skipped;
  ++s->overruns;
  return skipped;
}

}  // namespace vt::daemon
