// Per-stage timing of the loop (capture, metrics, adaptation, playback, render): the last
// samples of each, summarised as p50 / p99 / max for the status line, the log and the benchmarks.
// Recording is allocation-free; the summary sorts a copy.
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <vector>

namespace vt::daemon {

enum class Stage { kCapture, kMetrics, kAdaptation, kPlayback, kRender, kTick, kStartJitter };
inline constexpr int kStageCount = 7;
// "capture", "metrics", "adaptation", "playback", "render", "tick" (the whole tick) and
// "start-jitter" (how late a tick started after its deadline).
std::string_view StageName(Stage stage);

// Seconds on the steady clock, for timing stages: real time even when the loop runs on the
// virtual clock.
double StopwatchNow();

struct TimingSummary {
  long long samples = 0;  // recorded in all (the percentiles cover the last kWindow)
  double p50_s = 0;
  double p99_s = 0;
  double max_s = 0;  // over every sample, not only the window
};

class StageTimings {
 public:
  // Samples kept per stage for the percentiles: about 2 minutes at 30 Hz.
  static constexpr int kWindow = 4096;

  StageTimings();
  // Records that `stage` took `seconds` (>= 0).
  void Record(Stage stage, double seconds);
  TimingSummary Summary(Stage stage) const;
  // "capture p50 12 us p99 40 us max 90 us; metrics ..." for every stage with samples.
  std::string Report() const;
  // Forgets every sample: the summaries start over.
  void Reset();

 private:
  struct Series {
    std::vector<double> window;
    long long count = 0;
    double max_s = 0;
  };
  std::array<Series, kStageCount> series_;
};

}  // namespace vt::daemon
