// Seconds on CLOCK_MONOTONIC: the clock of the helper programs' loops (uplink, hub), which never
// jumps with the wall clock. Header-only.
#pragma once

#include <ctime>

namespace vt {

inline double MonotonicSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

}  // namespace vt
