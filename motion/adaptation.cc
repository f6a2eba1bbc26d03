#include "motion/adaptation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace vt::motion {

namespace {

std::string Format(const char* format, double a, double b = 0, double c = 0) {
  char buffer[160];
  std::snprintf(buffer, sizeof buffer, format, a, b, c);
  return buffer;
}

}  // namespace

AdaptationDecision AmplitudePolicy::Next(const RepetitionMetrics& m, double current,
                                         double prescribed) const {
  if (!s_.enabled) return {current, ""};
  const double floor = s_.min_fraction * prescribed;
  if (m.apex_m > s_.compliance_m) {
    const double lowest = std::max(floor, current - s_.max_step_down * prescribed);
    const double highest = current - s_.step_up * prescribed;
    const double next = std::clamp(std::min(m.reached_amplitude, highest), lowest, current);
    return {next, Format("the wrist came no closer than %.3f m to the apex (compliance %.3f m); "
                         "it reached %.2f of the path",
                         m.apex_m, s_.compliance_m, m.reached_amplitude)};
  }
  if (current < prescribed) {
    return {std::min(prescribed, current + s_.step_up * prescribed),
            Format("the reduced target was reached (%.3f m from the apex, compliance %.3f m)",
                   m.apex_m, s_.compliance_m)};
  }
  return {current, ""};
}

AdaptationDecision HoldPolicy::Next(const RepetitionMetrics& m, double current_s,
                                    double prescribed_s) const {
  if (!s_.enabled || prescribed_s <= 0) return {current_s, ""};
  if (m.hold_m > s_.threshold_m) {
    return {std::max(s_.min_fraction * prescribed_s, current_s * s_.shorten_factor),
            Format("the wrist drifted %.3f m from the hold point (threshold %.3f m)", m.hold_m,
                   s_.threshold_m)};
  }
  if (current_s < prescribed_s) {
    return {std::min(prescribed_s, current_s + s_.step_up * prescribed_s),
            Format("the hold was kept (at most %.3f m from the hold point, threshold %.3f m)",
                   m.hold_m, s_.threshold_m)};
  }
  return {current_s, ""};
}

AdaptationDecision SpeedPolicy::Next(const RepetitionMetrics& m, double current,
                                     double prescribed) const {
  if (!s_.enabled) return {current, ""};
  if (m.trajectory_m > s_.threshold_m) {
    return {std::max(s_.min_fraction * prescribed, current - s_.step_down * prescribed),
            Format("the mean wrist distance was %.3f m (trajectory threshold %.3f m)",
                   m.trajectory_m, s_.threshold_m)};
  }
  if (current < prescribed) {
    return {std::min(prescribed, current + s_.step_up * prescribed),
            Format("the movement was followed (mean distance %.3f m, threshold %.3f m)",
                   m.trajectory_m, s_.threshold_m)};
  }
  return {current, ""};
}

double WaitPolicy::Performance(const RepetitionMetrics& m) {
  return 0.5 * (m.trajectory_score + std::clamp(m.hold_completion, 0.0, 1.0));
}

AdaptationDecision WaitPolicy::Next(const RepetitionMetrics& m, double current_s,
                                    double prescribed_s) const {
  if (!s_.enabled) return {current_s, ""};
  const double performance = Performance(m);
  double next = current_s;
  std::string why;
  if (performance >= s_.good_performance) {
    next = current_s - s_.step_s;
    why = Format("performing well (%.2f >= %.2f)", performance, s_.good_performance);
  } else if (performance < s_.poor_performance) {
    next = current_s + s_.step_s;
    why = Format("struggling (%.2f < %.2f)", performance, s_.poor_performance);
  } else if (current_s != prescribed_s) {
    next = current_s < prescribed_s ? std::min(prescribed_s, current_s + s_.step_s)
                                    : std::max(prescribed_s, current_s - s_.step_s);
    why = Format("performing as expected (%.2f)", performance);
  }
  next = std::clamp(next, s_.min_s, std::max(s_.min_s, s_.max_s));
  if (why.empty()) why = "kept within the therapist's bounds";
  return {next, why};
}

std::string ChangeLogLine(std::string_view parameter, double from, double to,
                          std::string_view reason) {
  return std::string(parameter) + Format(" %.3g -> %.3g: ", from, to) + std::string(reason);
}

std::string UntrackedLogLine(int repetition) {
  return "repetition " + std::to_string(repetition + 1) +
         " was not tracked well enough: parameters kept";
}

Adapter::Adapter(const Prescription& prescribed, const AdaptationSettings& settings)
    : prescribed_(prescribed), current_(prescribed), settings_(settings) {}

AdaptationStep Adapter::Adapt(const RepetitionMetrics& m) {
  AdaptationStep step;
  if (!m.valid) {
    step.next = current_;
    step.log.push_back(UntrackedLogLine(m.repetition));
    return step;
  }
  struct Slot {
    std::string_view name;
    double* value;
    AdaptationDecision decision;
  };
  Slot slots[] = {
      {"amplitude", &current_.amplitude,
       AmplitudePolicy(settings_.amplitude).Next(m, current_.amplitude, prescribed_.amplitude)},
      {"hold", &current_.hold_s,
       HoldPolicy(settings_.hold).Next(m, current_.hold_s, prescribed_.hold_s)},
      {"speed", &current_.speed,
       SpeedPolicy(settings_.speed).Next(m, current_.speed, prescribed_.speed)},
      {"wait", &current_.wait_s,
       WaitPolicy(settings_.wait).Next(m, current_.wait_s, prescribed_.wait_s)},
  };
  for (Slot& slot : slots) {
    const double from = *slot.value;
    const double to = slot.decision.value;
    if (std::abs(to - from) < 1e-9) continue;
    *slot.value = to;
    step.log.push_back(ChangeLogLine(slot.name, from, to, slot.decision.reason));
    step.changes.push_back({slot.name, from, to, std::move(slot.decision.reason)});
  }
  step.next = current_;
  return step;
}

}  // namespace vt::motion
