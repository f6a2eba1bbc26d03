#include "hal/simulated_body_source.h"

#include <cmath>

namespace vt::hal {

namespace {

Result<std::unique_ptr<motion::SimulatedPatient>> MakePatient(
    const motion::PreparedExercise& prepared, const motion::PatientProfile& profile) {
  const motion::Exercise& exercise = prepared.exercise();
  auto patient = motion::SimulatedPatient::Create(exercise.skeleton(), exercise.clip,
                                                  exercise.analysis, profile);
  if (!patient) return patient.error();
  return std::make_unique<motion::SimulatedPatient>(std::move(*patient));
}

}  // namespace

Result<std::unique_ptr<SimulatedBodySource>> SimulatedBodySource::Create(
    std::shared_ptr<const motion::PreparedExercise> exercise,
    const motion::PatientProfile& profile) {
  if (exercise == nullptr) return Error{"", 0, "no exercise for the simulated patient"};
  auto patient = MakePatient(*exercise, profile);
  if (!patient) return patient.error();
  return std::unique_ptr<SimulatedBodySource>(
      new SimulatedBodySource(std::move(exercise), std::move(*patient)));
}

SourceStatus SimulatedBodySource::Poll(double now_s, BodyFrame* frame) {
  if (frame == nullptr || !std::isfinite(now_s)) return SourceStatus::kNoNewFrame;
  if (!started_) {
    started_ = true;
    start_now_s_ = now_s;
  }
  const long due = static_cast<long>(std::floor((now_s - start_now_s_) * kFrameRateHz + 1e-9));
  if (due <= last_frame_) return SourceStatus::kNoNewFrame;
  last_frame_ = due;
  frame->time_s = start_now_s_ + static_cast<double>(due) / kFrameRateHz;
  patient_->FrameAt(frame->time_s, &frame->positions, &frame->tracked);
  return SourceStatus::kNewFrame;
}

std::string SimulatedBodySource::Describe() const {
  return "simulated patient '" + patient_->profile().name + "'";
}

Status SimulatedBodySource::Observe(const RepetitionCue& cue) {
  // Another exercise on the screen: a new copy of it (the same file prepared again copies the
  // same motion, so it is kept, and with it the patient's state).
  if (cue.exercise != nullptr &&
      (cue.exercise->path() != exercise_->path() ||
       cue.exercise->correction_percent() != exercise_->correction_percent())) {
    auto patient = MakePatient(*cue.exercise, patient_->profile());
    if (!patient) return patient.error();
    patient_ = std::move(*patient);
    exercise_ = cue.exercise;
  }
  return patient_->BeginRepetition(cue.index, cue.start_s, cue.parameters);
}

}  // namespace vt::hal
