// Counting repetitions of an exercise on a continuous stream: a phase state machine with
// hysteresis over a smoothed scalar signal, fed one sample at a time (paper §5: the adaptation
// acts on "the next repetition", so the live loop has to know when one is done). The same rule
// gives the `reps` column of shared/data/labels.csv for KIMORE (shared/data/README.md).
#pragma once

#include <cstddef>
#include <span>
#include <vector>

namespace vt::motion {

struct RepetitionCounterOptions {
  // Signal levels at rest and at the top of a repetition, in the signal's units (e.g. metres of
  // wrist height, or arm lengths of a body-relative height). top_level may be below rest_level
  // (a signal that falls during a repetition); equal levels never count.
  double rest_level = 0.0;
  double top_level = 1.0;
  // Half-width of the hysteresis band around mid = (rest_level + top_level) / 2, as a fraction
  // of |top_level - rest_level|, in [0, 0.5). 0.1 as in shared/data/README.md's `reps`.
  double hysteresis_fraction = 0.1;
  // Causal moving mean over the last this many samples (>= 1; <= 1 means no smoothing); 5 as the
  // moving mean of §4.
  int smoothing_window = 5;
};

// Where the smoothed signal is, seen from rest toward the top. kRest: on the rest side of the
// band; kRising: inside the band, coming from rest; kTop: on the top side of the band; kFalling:
// inside the band, coming from the top.
enum class RepetitionPhase { kRest, kRising, kTop, kFalling };

// Counts repetitions: one each time the smoothed signal, having been on the rest side of
// mid - band, crosses to the top side of mid + band (counted on the rise). The first sample sets
// the phase: on the rest side of mid it is armed (kRest or kRising), else it is not (kTop or
// kFalling) and the first repetition needs a return to rest first. Deterministic: time is passed
// in, never read. Non-finite samples are ignored (a tracker that lost the joint).
class RepetitionCounter {
 public:
  explicit RepetitionCounter(const RepetitionCounterOptions& options);

  // Adds the sample `value` (signal units) taken at `time_s` (seconds, non-decreasing; not
  // checked, only reported back by last_repetition_time_s()).
  void Add(double time_s, double value);

  // Repetitions counted so far, >= 0.
  int repetitions() const { return repetitions_; }
  // The current phase; kRest before the first sample.
  RepetitionPhase phase() const { return phase_; }
  // Time (seconds, as passed to Add) of the sample that counted the last repetition; 0 before
  // the first one.
  double last_repetition_time_s() const { return last_repetition_time_s_; }
  // The smoothed signal at the last finite sample (signal units); 0 before the first one.
  double smoothed() const { return smoothed_; }
  const RepetitionCounterOptions& options() const { return options_; }

 private:
  RepetitionCounterOptions options_;
  // Signal mapped so that rest is negative and top positive: (value - mid) * direction.
  double direction_ = 1.0;
  double mid_ = 0.0;
  double band_ = 0.0;
  // The last min(window, samples) finite values, a ring buffer.
  std::vector<double> window_;
  size_t next_slot_ = 0;
  bool started_ = false;
  double smoothed_ = 0.0;
  RepetitionPhase phase_ = RepetitionPhase::kRest;
  int repetitions_ = 0;
  double last_repetition_time_s_ = 0.0;
};

// Levels for offline use from a whole recording (signal units): rest_level = the minimum and
// top_level = the maximum of the signal smoothed as RepetitionCounter smooths it (causal moving
// mean over `smoothing_window` samples), skipping non-finite samples; the other fields keep
// their defaults. For a signal that falls during a repetition, swap the two levels. An empty (or
// all non-finite) signal gives rest_level = top_level = 0, which never counts.
RepetitionCounterOptions LevelsFromSignal(std::span<const double> signal, int smoothing_window = 5);

}  // namespace vt::motion
