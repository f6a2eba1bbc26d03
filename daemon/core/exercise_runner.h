// One exercise of a program played live (paper §4-5): repetitions at the current parameters, the
// patient measured tick by tick, the parameters adapted at each repetition's end, the adapted wait
// before the next. Driven by the loop's clock; split into the loop's stages (metrics, adaptation,
// playback) so each can be timed. Never throws once loaded.
#pragma once

#include <memory>
#include <optional>

#include "base/result.h"
#include "config/daemon_config.h"
#include "hal/body_source.h"
#include "motion/adaptation.h"
#include "motion/body_points.h"
#include "motion/compliance.h"
#include "motion/exercise.h"
#include "motion/exercise_target.h"
#include "motion/parameterized_player.h"
#include "motion/prepared_exercise.h"
#include "motion/therapist_arm.h"

namespace vt::daemon {

// A finished repetition: what it was played with, what was measured, what changed.
struct RepetitionOutcome {
  int index = 0;  // 0-based within the exercise (sets run on)
  double start_s = 0;
  double end_s = 0;
  motion::Prescription parameters;
  motion::RepetitionMetrics metrics;
  motion::AdaptationStep adaptation;
};

class ExerciseRunner {
 public:
  enum class Phase {
    kReady,     // before a repetition, or after one was interrupted: StartRepetition next
    kPlaying,   // a repetition is being played and measured
    kWaiting,   // the adapted wait before the next repetition
    kFinished,  // every repetition of every set is done
  };

  // Prepares the first repetition of `exercise` from `prepared` (its demonstration, loaded and
  // corrected once: motion::PreparedExercise). `rate_hz` is the loop's: the prescribed target
  // range of motion is sampled at it. Errors name the demonstration.
  static Result<std::unique_ptr<ExerciseRunner>> Create(
      const config::ProgramExercise& exercise,
      std::shared_ptr<const motion::PreparedExercise> prepared, double rate_hz);

  Phase phase() const { return phase_; }
  int completed() const { return completed_; }
  int total() const { return total_; }
  const config::ProgramExercise& program_exercise() const { return program_; }
  const motion::Exercise& exercise() const { return prepared_->exercise(); }
  // The exercise as played, shared read-only with whoever copies it (the simulated patient).
  const std::shared_ptr<const motion::PreparedExercise>& prepared() const { return prepared_; }
  // The therapist's peak shoulder elevation over one repetition at the prescribed amplitude, as
  // the loop plays it (after the constraint correction), degrees; NaN when the arm is never
  // tracked. What the store keeps as the exercise's target range of motion.
  double prescribed_target_rom_deg() const { return prescribed_target_rom_deg_; }
  // The parameters the next (or current) repetition is played with.
  const motion::Prescription& parameters() const { return adapter_.current(); }

  // Starts the next repetition at `now_s` (from kReady; ignored in other phases).
  void StartRepetition(double now_s);
  // The repetition started since the last call (by StartRepetition or Adapt), as the screen
  // shows it: what the loop's write stage hands the body source. Empty when none started.
  std::optional<hal::RepetitionCue> TakeStartedRepetition();
  // Abandons the repetition in progress (the patient left, the sensor failed, STOP): it is not
  // counted and StartRepetition plays it again. A wait in progress is cut short too.
  void Interrupt();

  // Stage "metrics": the patient's points at `now_s` (null when none were seen this tick)
  // against the therapist's arm of the last Playback (what the screen showed).
  void Measure(double now_s, const motion::BodyPoints* patient);
  // Stage "adaptation": when the repetition's playback has ended by `now_s`, its metrics, the
  // next parameters and the outcome; when the wait has ended, starts the next repetition.
  std::optional<RepetitionOutcome> Adapt(double now_s);
  // Stage "playback": the therapist's pose at `now_s` (at rest outside a repetition).
  void Playback(double now_s);

  // The therapist's pose of the last Playback.
  const motion::LocalPose& therapist_pose() const { return sampler_.local_pose(); }
  const motion::ModelPose& therapist_model_pose() const { return sampler_.model_pose(); }
  // What the screen shows for the patient at the last Measure.
  const motion::TickFeedback& feedback() const { return feedback_; }
  motion::PlaybackPhase playback_phase() const { return playback_phase_; }
  const motion::ComplianceTracker& tracker() const { return tracker_; }

 private:
  ExerciseRunner(config::ProgramExercise program,
                 std::shared_ptr<const motion::PreparedExercise> prepared,
                 motion::ParameterizedPlayer player, double rate_hz);

  config::ProgramExercise program_;
  std::shared_ptr<const motion::PreparedExercise> prepared_;
  motion::ComplianceTracker tracker_;
  motion::TherapistArmSampler sampler_;
  motion::Adapter adapter_;
  motion::ParameterizedPlayer player_;
  Phase phase_ = Phase::kReady;
  int completed_ = 0;
  int total_ = 0;
  double start_s_ = 0;
  double wait_until_s_ = 0;
  std::optional<motion::ArmPose> therapist_arm_;
  motion::PlaybackPhase playback_phase_ = motion::PlaybackPhase::kWait;
  motion::TickFeedback feedback_;
  double prescribed_target_rom_deg_ = 0;
  std::optional<hal::RepetitionCue> started_;
};

}  // namespace vt::daemon
