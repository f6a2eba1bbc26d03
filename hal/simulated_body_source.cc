#include "hal/simulated_body_source.h"

#include <cmath>

namespace vt::hal {

Result<std::unique_ptr<SimulatedBodySource>> SimulatedBodySource::Create(
    const motion::Exercise& exercise, const motion::PatientProfile& profile) {
  auto patient = motion::SimulatedPatient::Create(exercise.skeleton(), exercise.clip,
                                                  exercise.analysis, profile);
  if (!patient) return patient.error();
  return std::unique_ptr<SimulatedBodySource>(new SimulatedBodySource(std::move(*patient)));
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
  patient_.FrameAt(frame->time_s, &frame->positions, &frame->tracked);
  return SourceStatus::kNewFrame;
}

std::string SimulatedBodySource::Describe() const {
  return "simulated patient '" + patient_.profile().name + "'";
}

Status SimulatedBodySource::ShowRepetition(int index, double start_s,
                                           const motion::Prescription& prescription) {
  return patient_.BeginRepetition(index, start_s, prescription);
}

}  // namespace vt::hal
