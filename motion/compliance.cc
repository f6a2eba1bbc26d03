#include "motion/compliance.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "motion/repetition_score.h"

namespace vt::motion {

namespace {
// Longest interval one tick stands for, seconds: after a stall (a dropped sensor, a paused
// loop) the gap is not counted as time held or time in violation.
constexpr double kMaxTickIntervalS = 0.25;

bool IsActive(PlaybackPhase phase) {
  return phase == PlaybackPhase::kInit || phase == PlaybackPhase::kHold ||
         phase == PlaybackPhase::kReturn;
}
}  // namespace

ComplianceTracker::ComplianceTracker(const ExerciseTarget& target,
                                     const ComplianceSettings& settings)
    : target_(&target),
      settings_(settings),
      patient_side_(settings.mirror ? OppositeSide(target.side()) : target.side()) {
  wrist_name_ = patient_side_ == Side::kLeft ? "WristLeft" : "WristRight";
  const auto& all = target.constraints();
  checks_.assign(all.begin(), all.begin() + std::min<size_t>(all.size(), kMaxChecks));
  for (const ConstraintCheck& check : checks_) reminders_.push_back(ConstraintReminder(check));
  check_states_.resize(checks_.size());
  BeginRepetition(0, target.frames().front(), 1.0, 0.0);
}

std::optional<ArmPose> ComplianceTracker::ObservePatient(double time_s, const BodyPoints& points) {
  arm_length_.Add(time_s, points, patient_side_);
  return ObserveArm(points, patient_side_, settings_.mirror, arm_length_.arm_length_m());
}

void ComplianceTracker::BeginRepetition(int index, const ArmPose& apex, double amplitude,
                                        double hold_s) {
  repetition_ = index;
  apex_ = apex;
  amplitude_ = amplitude;
  hold_s_ = hold_s;
  has_last_time_ = false;
  active_ticks_ = tracked_ticks_ = 0;
  distance_sum_m_ = 0;
  apex_min_m_ = std::numeric_limits<double>::infinity();
  hold_max_m_ = 0;
  hold_time_s_ = hold_within_s_ = 0;
  reached_ = 0;
  rom_.Reset();
  target_rom_.Reset();
  std::fill(check_states_.begin(), check_states_.end(), CheckState{});
  feedback_ = TickFeedback{};
  history_size_ = history_next_ = 0;
  hold_began_s_ = -1;
}

const TickFeedback& ComplianceTracker::Observe(double time_s, PlaybackPhase phase,
                                               const ArmPose& therapist,
                                               const std::optional<ArmPose>& patient) {
  const double dt =
      has_last_time_ ? std::clamp(time_s - last_time_s_, 0.0, kMaxTickIntervalS) : 0.0;
  has_last_time_ = true;
  last_time_s_ = time_s;
  const double scale = target_->arm_length_m();
  feedback_ = TickFeedback{};
  const bool active = IsActive(phase);
  history_[history_next_] = therapist.wrist;
  history_time_s_[history_next_] = time_s;
  history_next_ = (history_next_ + 1) % kHistoryCapacity;
  history_size_ = std::min(history_size_ + 1, kHistoryCapacity);
  if (phase != PlaybackPhase::kHold) {
    hold_began_s_ = -1;
  } else if (hold_began_s_ < 0) {
    hold_began_s_ = time_s;
  }
  // The patient had their reaction time to arrive in the hold (half of a shorter hold).
  const bool judging_hold =
      phase == PlaybackPhase::kHold &&
      time_s - hold_began_s_ >= std::min(settings_.reaction_time_s, 0.5 * hold_s_);
  if (active) {
    ++active_ticks_;
    target_rom_.Add(therapist);
    if (judging_hold) hold_time_s_ += dt;
  }
  if (!patient) return feedback_;

  // The nearest therapist wrist shown within the reaction window; the arrow points to the newest.
  double nearest = (therapist.wrist - patient->wrist).squaredNorm();
  for (int i = 0; i < history_size_; ++i) {
    if (time_s - history_time_s_[i] > settings_.reaction_time_s) continue;
    nearest = std::min(nearest, (history_[i] - patient->wrist).squaredNorm());
  }
  const Eigen::Vector3d to_target = therapist.wrist - patient->wrist;
  feedback_.tracked = true;
  feedback_.distance_m = std::sqrt(nearest) * scale;
  if (feedback_.distance_m > settings_.hold_tolerance_m) {
    feedback_.has_arrow = true;
    feedback_.arrow.joint = wrist_name_;
    feedback_.arrow.direction = ToSensorDirection(*patient, to_target.normalized());
    feedback_.arrow.magnitude_m = feedback_.distance_m;
  }
  if (!active) return feedback_;

  ++tracked_ticks_;
  distance_sum_m_ += feedback_.distance_m;
  const double apex_distance_m = (patient->wrist - apex_.wrist).norm() * scale;
  apex_min_m_ = std::min(apex_min_m_, apex_distance_m);
  if (phase != PlaybackPhase::kReturn) {
    reached_ = std::max(reached_, target_->InitPathFraction(patient->wrist));
  }
  if (judging_hold) {
    hold_max_m_ = std::max(hold_max_m_, apex_distance_m);
    if (apex_distance_m <= settings_.hold_tolerance_m) hold_within_s_ += dt;
  }
  rom_.Add(*patient);
  for (size_t i = 0; i < checks_.size(); ++i) {
    CheckState& state = check_states_[i];
    const double deviation = ConstraintDeviationM(checks_[i], *patient);
    state.max_deviation_m = std::max(state.max_deviation_m, deviation);
    if (deviation <= settings_.constraint_tolerance_m) {
      state.run_s = 0;
      continue;
    }
    const bool was_violating = state.run_s >= settings_.constraint_min_duration_s;
    state.run_s += dt;
    if (state.run_s >= settings_.constraint_min_duration_s) {
      state.violated_s += was_violating ? dt : state.run_s;
      feedback_.reminders |= 1u << i;
    }
  }
  return feedback_;
}

RepetitionMetrics ComplianceTracker::FinishRepetition() const {
  RepetitionMetrics m;
  m.repetition = repetition_;
  m.tracked_fraction =
      active_ticks_ > 0 ? static_cast<double>(tracked_ticks_) / active_ticks_ : 0.0;
  m.valid = tracked_ticks_ > 0 && 2 * tracked_ticks_ >= active_ticks_;
  if (tracked_ticks_ > 0) {
    m.trajectory_m = distance_sum_m_ / tracked_ticks_;
    m.apex_m = apex_min_m_;
  }
  m.hold_m = hold_max_m_;
  m.hold_completion = hold_s_ > 0 && hold_time_s_ > 0 ? hold_within_s_ / hold_time_s_ : 1.0;
  m.reached_amplitude = reached_;
  m.target_amplitude = amplitude_;
  for (size_t i = 0; i < checks_.size(); ++i) {
    const CheckState& state = check_states_[i];
    ConstraintResult r;
    r.joint = CheckedJointName(checks_[i], patient_side_);
    r.reference = CheckReferenceName(checks_[i], patient_side_);
    r.type = CheckConstraintType(checks_[i]);
    r.max_deviation_m = state.max_deviation_m;
    r.violated_s = state.violated_s;
    r.violated = state.violated_s > 0;
    r.reminder = reminders_[i];
    r.reminder_phrase = ConstraintReminderPhrase(checks_[i]);
    m.violations += r.violated ? 1 : 0;
    m.constraints.push_back(std::move(r));
  }
  m.rom = rom_.peak();
  m.target_rom = target_rom_.peak();
  ScoreRepetition(settings_, &m);
  return m;
}

}  // namespace vt::motion
