// Compliance of a tracked patient with the virtual therapist, tick by tick and per repetition
// (paper §5): the metrics that the four adaptation strategies and the score use, and the
// feedback the screen shows. Deterministic: time is passed in, nothing is read from a clock.
//
// Distances compare the patient's and the therapist's arms in their own body-relative frames
// (arm lengths, motion/arm_pose.h) and are reported in metres at the demonstrator's arm length.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "motion/arm_pose.h"
#include "motion/compliance_settings.h"
#include "motion/constraints.h"
#include "motion/exercise_target.h"
#include "motion/parameterized_player.h"
#include "motion/range_of_motion.h"

namespace vt::motion {

// One constraint checked over a repetition.
struct ConstraintResult {
  std::string joint;      // the patient's joint, Kinect v2 name, e.g. "ElbowRight"
  std::string reference;  // its frame of reference, e.g. "ShoulderRight"
  ConstraintType type = ConstraintType::kPoint;
  double max_deviation_m = 0;
  // Seconds spent in runs over the tolerance that lasted at least the minimum duration.
  double violated_s = 0;
  bool violated = false;
  std::string reminder;  // e.g. "Keep your elbow straight"
  FeedbackPhrase reminder_phrase = FeedbackPhrase::kNone;  // the same, as a phrase
};

struct RepetitionMetrics {
  int repetition = 0;  // 0-based
  // Enough of the repetition was tracked to judge it: at least half of its ticks. The
  // adaptation leaves the parameters alone after an invalid repetition.
  bool valid = false;
  double tracked_fraction = 0;
  // Trajectory compliance: the mean end-effector distance over init, hold and return, metres.
  double trajectory_m = 0;
  // The minimum distance to the apex at the target amplitude, metres.
  double apex_m = 0;
  // The maximum distance from the hold point during the hold, metres (0 without a hold).
  double hold_m = 0;
  // Fraction of the hold's duration spent within the hold tolerance, [0, 1] (1 without a hold).
  double hold_completion = 1;
  // How far along the demonstrated init path the patient's wrist got, [0, 1], and where the
  // repetition's target was (its amplitude a).
  double reached_amplitude = 0;
  double target_amplitude = 1;
  std::vector<ConstraintResult> constraints;
  int violations = 0;  // constraints violated
  // Range of motion: the patient's peak shoulder elevation and its plane, and the therapist's.
  ShoulderAngles rom;
  ShoulderAngles target_rom;
  // 1 - trajectory_m / score_distance_m clamped to [0, 1] (motion/repetition_score.h).
  double trajectory_score = 0;
  double score = 0;  // 0..100
  // The score's band and the advice on its weakest part (a violated constraint's reminder
  // first), and both as one English text: "Good. Keep your elbow straight."
  FeedbackPhrase score_band = FeedbackPhrase::kNone;
  FeedbackPhrase score_advice = FeedbackPhrase::kNone;
  std::string score_text;
};

// A direction-of-correction arrow: where the patient's joint should move.
struct CorrectionArrow {
  std::string_view joint;  // Kinect v2 name of the patient's joint, e.g. "WristRight"
  // Unit direction in the patient's sensor frame (x to the sensor's left, y up, z toward the
  // person), for drawing on the tracked figure.
  Eigen::Vector3d direction = Eigen::Vector3d::Zero();
  double magnitude_m = 0;
};

// What the screen shows at one tick.
struct TickFeedback {
  bool tracked = false;
  // End-effector distance from the therapist's, metres (0 when untracked).
  double distance_m = 0;
  // Shown while the distance exceeds the hold tolerance.
  bool has_arrow = false;
  CorrectionArrow arrow;
  // Bit i set: constraint check i is being violated now (run longer than the minimum duration);
  // ComplianceTracker::reminder(i) is its text.
  uint32_t reminders = 0;
};

class ComplianceTracker {
 public:
  // The therapist's wrist positions kept for the reaction window: 0.5 s at up to 120 Hz.
  static constexpr int kHistoryCapacity = 64;
  // At most this many constraint checks are tracked (one bit each in TickFeedback::reminders).
  static constexpr int kMaxChecks = 32;

  // `target` must outlive the tracker.
  ComplianceTracker(const ExerciseTarget& target, const ComplianceSettings& settings);

  // The patient's arm that copies the therapist's: the same side, or the opposite in mirror mode.
  Side patient_side() const { return patient_side_; }

  // The patient's arm from their tracked points at `time_s`, updating the arm-length estimate;
  // nullopt when a needed point is untracked.
  std::optional<ArmPose> ObservePatient(double time_s, const BodyPoints& points);

  // Starts repetition `index` (0-based): `apex` is the therapist's arm at the apex of the target
  // amplitude `amplitude` (the hold posture), `hold_s` the hold asked for. Discards an
  // unfinished repetition.
  void BeginRepetition(int index, const ArmPose& apex, double amplitude, double hold_s);

  // One tick at `time_s` (non-decreasing): the therapist's `phase` and arm now, the patient's arm
  // (nullopt when untracked). Init, hold and return ticks count for the metrics; the others give
  // feedback only. The distance is to the nearest therapist wrist of the reaction window
  // (ComplianceSettings::reaction_time_s). Allocation-free.
  const TickFeedback& Observe(double time_s, PlaybackPhase phase, const ArmPose& therapist,
                              const std::optional<ArmPose>& patient);

  // The metrics of the repetition begun last, scored (motion/repetition_score.h).
  RepetitionMetrics FinishRepetition() const;

  int check_count() const { return static_cast<int>(checks_.size()); }
  const std::string& reminder(int check) const { return reminders_[check]; }
  FeedbackPhrase reminder_phrase(int check) const {
    return ConstraintReminderPhrase(checks_[check]);
  }
  const ConstraintCheck& check(int index) const { return checks_[index]; }
  const ComplianceSettings& settings() const { return settings_; }

 private:
  struct CheckState {
    double max_deviation_m = 0;
    double run_s = 0;
    double violated_s = 0;
  };

  const ExerciseTarget* target_;
  ComplianceSettings settings_;
  Side patient_side_;
  std::string wrist_name_;
  std::vector<ConstraintCheck> checks_;
  std::vector<std::string> reminders_;
  ArmLengthEstimator arm_length_;

  // The repetition in progress.
  int repetition_ = 0;
  ArmPose apex_;
  double amplitude_ = 1;
  double hold_s_ = 0;
  bool has_last_time_ = false;
  double last_time_s_ = 0;
  int active_ticks_ = 0;
  int tracked_ticks_ = 0;
  double distance_sum_m_ = 0;
  double apex_min_m_ = 0;
  double hold_max_m_ = 0;
  double hold_time_s_ = 0;
  double hold_within_s_ = 0;
  double reached_ = 0;
  RangeOfMotionTracker rom_;
  RangeOfMotionTracker target_rom_;
  std::vector<CheckState> check_states_;
  TickFeedback feedback_;
  // The therapist's recent wrists (ring buffer) and when they were shown.
  std::array<Eigen::Vector3d, kHistoryCapacity> history_{};
  std::array<double, kHistoryCapacity> history_time_s_{};
  int history_size_ = 0;
  int history_next_ = 0;
  double hold_began_s_ = -1;  // when the therapist's current hold began; -1 outside a hold
};

}  // namespace vt::motion
