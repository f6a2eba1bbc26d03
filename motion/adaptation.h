// The four adaptation strategies of paper §5, one policy per strategy, combined per repetition:
// after each repetition the metrics decide the next repetition's amplitude, hold, speed and wait.
// Deterministic; every change comes with the reason, for the session log and the clinician.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "motion/adaptation_settings.h"
#include "motion/compliance.h"
#include "motion/parameterized_player.h"

namespace vt::motion {

// One policy's decision: the next value and why (empty when unchanged for lack of a reason, e.g.
// the strategy is disabled).
struct AdaptationDecision {
  double value = 0;
  std::string reason;
};

// §5 Amplitude: "If the minimum distance is larger than the amplitude compliance parameter ...
// the next exercise execution will have the target amplitude lowered to become within the
// compliance range. If in a subsequent repetition the user reaches the current (reduced) target
// amplitude, then the next target amplitude will be increased towards the original".
// Lowered to the amplitude the patient reached, by at least step_up and at most max_step_down
// (fractions of the prescription), never below min_fraction of it; raised by step_up.
class AmplitudePolicy {
 public:
  explicit AmplitudePolicy(const AmplitudeAdaptationSettings& s) : s_(s) {}
  AdaptationDecision Next(const RepetitionMetrics& m, double current, double prescribed) const;

 private:
  AmplitudeAdaptationSettings s_;
};

// §5 Hold Time: shorter when the maximum distance from the hold point exceeds the threshold,
// "gradually increased back to its previous value" when the hold is kept.
class HoldPolicy {
 public:
  explicit HoldPolicy(const HoldAdaptationSettings& s) : s_(s) {}
  AdaptationDecision Next(const RepetitionMetrics& m, double current_s, double prescribed_s) const;

 private:
  HoldAdaptationSettings s_;
};

// §5 Speed Execution: slower when the mean end-effector distance is above the trajectory
// compliance threshold, "gradually adjusted back" when under it.
class SpeedPolicy {
 public:
  explicit SpeedPolicy(const SpeedAdaptationSettings& s) : s_(s) {}
  AdaptationDecision Next(const RepetitionMetrics& m, double current, double prescribed) const;

 private:
  SpeedAdaptationSettings s_;
};

// §5 Wait-Time: "A performance metric based on averaging the trajectory compliance and the hold
// phase completion": shorter when performing well, longer otherwise, within the bounds.
class WaitPolicy {
 public:
  explicit WaitPolicy(const WaitAdaptationSettings& s) : s_(s) {}
  // The performance metric, [0, 1]: the mean of the trajectory score and the hold completion.
  static double Performance(const RepetitionMetrics& m);
  AdaptationDecision Next(const RepetitionMetrics& m, double current_s, double prescribed_s) const;

 private:
  WaitAdaptationSettings s_;
};

// A change of one parameter between two repetitions.
struct ParameterChange {
  std::string_view parameter;  // "amplitude", "hold", "speed" or "wait"
  double from = 0;
  double to = 0;
  std::string reason;
};

struct AdaptationStep {
  Prescription next;  // the next repetition's parameters
  std::vector<ParameterChange> changes;
  // One line per change or decision ("amplitude 0.90 -> 0.81: ..."), for the log.
  std::vector<std::string> log;
};

// The log's line for one change: "amplitude 0.9 -> 0.81: <reason>" (the report writes the
// stored changes with it, so its lines are the loop's).
std::string ChangeLogLine(std::string_view parameter, double from, double to,
                          std::string_view reason);
// The log's line for repetition `repetition` (0-based) when it was not tracked well enough to
// adapt.
std::string UntrackedLogLine(int repetition);

// The four policies over one exercise's prescription. The repetition count is never changed.
class Adapter {
 public:
  // `prescribed` must be valid (ValidatePrescription).
  Adapter(const Prescription& prescribed, const AdaptationSettings& settings);

  const Prescription& prescribed() const { return prescribed_; }
  // The parameters of the next repetition.
  const Prescription& current() const { return current_; }

  // Decides the next repetition's parameters from the metrics of the one just finished and makes
  // them current. An invalid repetition (not tracked) changes nothing.
  AdaptationStep Adapt(const RepetitionMetrics& metrics);

 private:
  Prescription prescribed_;
  Prescription current_;
  AdaptationSettings settings_;
};

}  // namespace vt::motion
