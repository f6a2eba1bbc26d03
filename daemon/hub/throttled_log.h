// One stderr line per event, at most `burst` lines in each `window_s` (STYLE.md, ros2_control's
// throttled warning): a unit that sends garbage all day must not fill the journal, and the first
// lines of a burst are the ones that say what went wrong. What was left out is counted, and the
// next line logged says how many.
#pragma once

#include <cstdint>
#include <string>

namespace vt::daemon::hub {

class ThrottledLog {
 public:
  // `prefix` begins every line ("vtherapist-hub: "); burst >= 1 lines per window_s > 0.
  ThrottledLog(std::string prefix, int burst, double window_s);

  // Logs `line` at `now_s` (any monotonic seconds) unless the window's lines are spent; returns
  // whether it was written.
  bool Log(double now_s, const std::string& line);

  int64_t suppressed() const { return suppressed_total_; }

 private:
  std::string prefix_;
  int burst_;
  double window_s_;
  double window_start_s_ = -1e300;
  int written_in_window_ = 0;
  int64_t suppressed_since_ = 0;  // not logged since the last line written
  int64_t suppressed_total_ = 0;
};

}  // namespace vt::daemon::hub
