#include "daemon/core/exercise_runner.h"

#include <limits>
#include <utility>

namespace vt::daemon {

namespace {

motion::Prescription Once(motion::Prescription p) {
  p.repetitions = 1;
  return p;
}

}  // namespace

Result<std::unique_ptr<ExerciseRunner>> ExerciseRunner::Create(
    const config::ProgramExercise& program,
    std::shared_ptr<const motion::PreparedExercise> prepared, double rate_hz) {
  const motion::Exercise& exercise = prepared->exercise();
  auto player = motion::ParameterizedPlayer::Prepare(exercise.skeleton(), exercise.clip,
                                                     exercise.analysis, Once(program.prescription));
  if (!player) return Error{prepared->path(), 0, player.error().reason};
  return std::unique_ptr<ExerciseRunner>(
      new ExerciseRunner(program, std::move(prepared), std::move(*player), rate_hz));
}

ExerciseRunner::ExerciseRunner(config::ProgramExercise program,
                               std::shared_ptr<const motion::PreparedExercise> prepared,
                               motion::ParameterizedPlayer player, double rate_hz)
    : program_(std::move(program)),
      prepared_(std::move(prepared)),
      tracker_(prepared_->target(), program_.compliance),
      sampler_(prepared_->exercise().skeleton(), prepared_->target()),
      adapter_(program_.prescription, program_.adaptation),
      player_(std::move(player)),
      total_(program_.sets * program_.prescription.repetitions) {
  // The player is the first repetition's, at the prescribed amplitude.
  prescribed_target_rom_deg_ = motion::PeakElevationDeg(sampler_, player_, rate_hz)
                                   .value_or(std::numeric_limits<double>::quiet_NaN());
  therapist_arm_ = sampler_.Sample(player_, 0.0);
}

void ExerciseRunner::StartRepetition(double now_s) {
  if (phase_ != Phase::kReady) return;
  const motion::Prescription parameters = Once(adapter_.current());
  // The adapted parameters were validated by the policies' bounds; a failure here would be a
  // bug, and the previous repetition's player is kept rather than stopping the session.
  const motion::Exercise& exercise = prepared_->exercise();
  if (auto player = motion::ParameterizedPlayer::Prepare(exercise.skeleton(), exercise.clip,
                                                         exercise.analysis, parameters)) {
    player_ = std::move(*player);
  }
  const auto apex = sampler_.Sample(player_, player_.init_duration());
  tracker_.BeginRepetition(completed_, apex ? *apex : prepared_->target().frames().front(),
                           parameters.amplitude, parameters.hold_s);
  start_s_ = now_s;
  phase_ = Phase::kPlaying;
  therapist_arm_ = sampler_.Sample(player_, 0.0);
  playback_phase_ = motion::PlaybackPhase::kInit;
  started_ = hal::RepetitionCue{completed_, now_s, parameters, prepared_};
}

std::optional<hal::RepetitionCue> ExerciseRunner::TakeStartedRepetition() {
  std::optional<hal::RepetitionCue> cue = std::move(started_);
  started_.reset();
  return cue;
}

void ExerciseRunner::Interrupt() {
  if (phase_ == Phase::kPlaying || phase_ == Phase::kWaiting) phase_ = Phase::kReady;
  feedback_ = motion::TickFeedback{};
}

void ExerciseRunner::Measure(double now_s, const motion::BodyPoints* patient) {
  if (phase_ != Phase::kPlaying || !therapist_arm_) {
    feedback_ = motion::TickFeedback{};
    return;
  }
  std::optional<motion::ArmPose> seen;
  if (patient != nullptr) seen = tracker_.ObservePatient(now_s, *patient);
  feedback_ = tracker_.Observe(now_s, playback_phase_, *therapist_arm_, seen);
}

std::optional<RepetitionOutcome> ExerciseRunner::Adapt(double now_s) {
  if (phase_ == Phase::kWaiting && now_s >= wait_until_s_) {
    phase_ = Phase::kReady;
    StartRepetition(now_s);
    return std::nullopt;
  }
  if (phase_ != Phase::kPlaying || now_s - start_s_ < player_.duration()) return std::nullopt;
  RepetitionOutcome outcome;
  outcome.index = completed_;
  outcome.start_s = start_s_;
  outcome.end_s = now_s;
  outcome.parameters = Once(adapter_.current());
  outcome.metrics = tracker_.FinishRepetition();
  outcome.adaptation = adapter_.Adapt(outcome.metrics);
  ++completed_;
  if (completed_ >= total_) {
    phase_ = Phase::kFinished;
  } else {
    phase_ = Phase::kWaiting;
    wait_until_s_ = now_s + adapter_.current().wait_s;
  }
  return outcome;
}

void ExerciseRunner::Playback(double now_s) {
  if (phase_ == Phase::kPlaying) {
    const double t = now_s - start_s_;
    playback_phase_ = player_.StateAt(t).phase;
    therapist_arm_ = sampler_.Sample(player_, t);
  } else {
    // At rest: the end of the last repetition (its start posture).
    playback_phase_ = motion::PlaybackPhase::kWait;
    therapist_arm_ = sampler_.Sample(player_, player_.duration());
  }
}

}  // namespace vt::daemon
