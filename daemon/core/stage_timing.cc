#include "daemon/core/stage_timing.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

namespace vt::daemon {

double StopwatchNow() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

std::string_view StageName(Stage stage) {
  switch (stage) {
    case Stage::kCapture:
      return "capture";
    case Stage::kMetrics:
      return "metrics";
    case Stage::kAdaptation:
      return "adaptation";
    case Stage::kPlayback:
      return "playback";
    case Stage::kRender:
      return "render";
    case Stage::kTick:
      return "tick";
    case Stage::kStartJitter:
      return "start-jitter";
  }
  return "unknown";
}

StageTimings::StageTimings() { Reset(); }

void StageTimings::Reset() {
  for (Series& s : series_) {
    s.window.assign(kWindow, 0.0);
    s.count = 0;
    s.max_s = 0;
  }
}

void StageTimings::Record(Stage stage, double seconds) {
  Series& s = series_[static_cast<int>(stage)];
  s.window[static_cast<size_t>(s.count % kWindow)] = seconds;
  ++s.count;
  s.max_s = std::max(s.max_s, seconds);
}

TimingSummary StageTimings::Summary(Stage stage) const {
  const Series& s = series_[static_cast<int>(stage)];
  TimingSummary summary;
  summary.samples = s.count;
  summary.max_s = s.max_s;
  const auto n = static_cast<size_t>(std::min<long long>(s.count, kWindow));
  if (n == 0) return summary;
  std::vector<double> sorted(s.window.begin(), s.window.begin() + static_cast<std::ptrdiff_t>(n));
  std::sort(sorted.begin(), sorted.end());
  auto at = [&](double q) {
    return sorted[std::min(n - 1, static_cast<size_t>(std::ceil(q * static_cast<double>(n))) - 1)];
  };
  summary.p50_s = at(0.50);
  summary.p99_s = at(0.99);
  return summary;
}

std::string StageTimings::Report() const {
  std::string out;
  for (int i = 0; i < kStageCount; ++i) {
    const TimingSummary s = Summary(static_cast<Stage>(i));
    if (s.samples == 0) continue;
    char line[160];
    std::snprintf(line, sizeof line, "%s%s p50 %.0f us p99 %.0f us max %.0f us",
                  out.empty() ? "" : "; ", std::string(StageName(static_cast<Stage>(i))).c_str(),
                  s.p50_s * 1e6, s.p99_s * 1e6, s.max_s * 1e6);
    out += line;
  }
  return out;
}

}  // namespace vt::daemon
