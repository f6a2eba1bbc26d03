#include "daemon/hub/throttled_log.h"

#include <algorithm>
#include <cstdio>
#include <utility>

namespace vt::daemon::hub {

ThrottledLog::ThrottledLog(std::string prefix, int burst, double window_s)
    : prefix_(std::move(prefix)), burst_(std::max(1, burst)), window_s_(window_s) {}

bool ThrottledLog::Log(double now_s, const std::string& line) {
  if (now_s - window_start_s_ >= window_s_) {
    window_start_s_ = now_s;
    written_in_window_ = 0;
  }
  if (written_in_window_ >= burst_) {
    ++suppressed_since_;
    ++suppressed_total_;
    return false;
  }
  ++written_in_window_;
  std::string text = prefix_ + line;
  if (suppressed_since_ > 0) {
    text += " (" + std::to_string(suppressed_since_) + " more not logged before this one)";
    suppressed_since_ = 0;
  }
  std::fprintf(stderr, "%s\n", text.c_str());
  return true;
}

}  // namespace vt::daemon::hub
