#include "motion/repetition_counter.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace vt::motion {
namespace {

size_t WindowSize(int smoothing_window) {
  return static_cast<size_t>(std::max(1, smoothing_window));
}

// Causal moving mean over a ring buffer: stores `value` in `window` (at most `capacity` values,
// the oldest overwritten at `next_slot`) and returns the mean of the values it holds.
double PushAndMean(std::vector<double>& window, size_t& next_slot, size_t capacity, double value) {
  if (window.size() < capacity) {
    window.push_back(value);
  } else {
    window[next_slot] = value;
    next_slot = (next_slot + 1) % capacity;
  }
  // Summed afresh each time (windows are a few samples), so no rounding drift accumulates.
  return std::accumulate(window.begin(), window.end(), 0.0) / static_cast<double>(window.size());
}

}  // namespace

RepetitionCounter::RepetitionCounter(const RepetitionCounterOptions& options)
    : options_(options),
      direction_(options.top_level >= options.rest_level ? 1.0 : -1.0),
      mid_(0.5 * (options.rest_level + options.top_level)),
      band_(options.hysteresis_fraction * std::abs(options.top_level - options.rest_level)) {
  window_.reserve(WindowSize(options.smoothing_window));
}

void RepetitionCounter::Add(double time_s, double value) {
  if (!std::isfinite(value)) return;
  smoothed_ = PushAndMean(window_, next_slot_, WindowSize(options_.smoothing_window), value);
  // Equal levels: no band to cross, so nothing is a repetition.
  if (options_.top_level == options_.rest_level) return;

  // Positive toward the top, whatever the direction of the signal.
  const double toward_top = (smoothed_ - mid_) * direction_;
  if (!started_) {
    started_ = true;
    const bool armed = toward_top < 0.0;  // shared/data/README.md: "below when h(0) < mid"
    if (armed) {
      phase_ = toward_top < -band_ ? RepetitionPhase::kRest : RepetitionPhase::kRising;
    } else {
      phase_ = toward_top > band_ ? RepetitionPhase::kTop : RepetitionPhase::kFalling;
    }
    return;
  }
  const bool armed = phase_ == RepetitionPhase::kRest || phase_ == RepetitionPhase::kRising;
  if (toward_top > band_) {
    if (armed) {
      ++repetitions_;
      last_repetition_time_s_ = time_s;
    }
    phase_ = RepetitionPhase::kTop;
  } else if (toward_top < -band_) {
    phase_ = RepetitionPhase::kRest;
  } else {
    phase_ = armed ? RepetitionPhase::kRising : RepetitionPhase::kFalling;
  }
}

RepetitionCounterOptions LevelsFromSignal(std::span<const double> signal, int smoothing_window) {
  RepetitionCounterOptions options;
  options.smoothing_window = smoothing_window;
  options.rest_level = 0.0;
  options.top_level = 0.0;
  const size_t capacity = WindowSize(smoothing_window);
  std::vector<double> window;
  window.reserve(capacity);
  size_t next_slot = 0;
  bool any = false;
  for (const double value : signal) {
    if (!std::isfinite(value)) continue;
    const double smoothed = PushAndMean(window, next_slot, capacity, value);
    if (!any) {
      options.rest_level = options.top_level = smoothed;
      any = true;
    } else {
      options.rest_level = std::min(options.rest_level, smoothed);
      options.top_level = std::max(options.top_level, smoothed);
    }
  }
  return options;
}

}  // namespace vt::motion
