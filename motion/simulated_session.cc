#include "motion/simulated_session.h"

#include <cmath>

#include "motion/body_points.h"
#include "motion/exercise_target.h"
#include "motion/therapist_arm.h"

namespace vt::motion {

Result<std::vector<SimulatedRepetition>> SimulateAdaptation(const Skeleton& skeleton,
                                                            const Clip& clip,
                                                            const ExerciseAnalysis& analysis,
                                                            const PatientProfile& profile,
                                                            const SimulationOptions& options) {
  if (!(options.tick_hz > 0) || !std::isfinite(options.tick_hz)) {
    return Error{"", 0, "the tick rate must be > 0 Hz"};
  }
  if (auto ok = ValidatePrescription(options.prescription); !ok) return ok.error();
  auto target = ExerciseTarget::Build(skeleton, clip, analysis);
  if (!target) return target.error();
  auto patient = SimulatedPatient::Create(skeleton, clip, analysis, profile);
  if (!patient) return patient.error();

  ComplianceTracker tracker(*target, options.compliance);
  TherapistArmSampler therapist(skeleton, *target);
  const StreamBodyPoints patient_points(patient->joint_names());
  Adapter adapter(options.prescription, options.adaptation);
  std::vector<Eigen::Vector3d> positions;
  std::vector<uint8_t> tracked;
  const double dt = 1.0 / options.tick_hz;
  long tick = 0;  // time = tick * dt, so long sessions do not accumulate rounding

  std::vector<SimulatedRepetition> repetitions;
  for (int r = 0; r < options.prescription.repetitions; ++r) {
    if (options.before_repetition) options.before_repetition(r, *patient);
    Prescription once = adapter.current();
    once.repetitions = 1;
    auto player = ParameterizedPlayer::Prepare(skeleton, clip, analysis, once);
    if (!player) return player.error();
    const double start_s = static_cast<double>(tick) * dt;
    const auto apex = therapist.Sample(*player, player->init_duration());
    if (!apex) return Error{"", 0, "the therapist's pose has degenerate body axes"};
    tracker.BeginRepetition(r, *apex, once.amplitude, once.hold_s);
    if (auto ok = patient->BeginRepetition(r, start_s, once); !ok) return ok.error();

    const double end_s = start_s + player->duration() + once.wait_s;
    for (double t = start_s; t < end_s; t = static_cast<double>(++tick) * dt) {
      const double local_t = t - start_s;
      const PlaybackPhase phase = local_t <= player->duration() ? player->StateAt(local_t).phase
                                                                : PlaybackPhase::kWait;
      const auto arm = therapist.Sample(*player, local_t);
      if (!arm) continue;
      patient->FrameAt(t, &positions, &tracked);
      const auto seen = tracker.ObservePatient(t, patient_points.Extract(positions, tracked));
      tracker.Observe(t, phase, *arm, seen);
    }
    SimulatedRepetition rep;
    rep.parameters = once;
    rep.start_s = start_s;
    rep.metrics = tracker.FinishRepetition();
    rep.adaptation = adapter.Adapt(rep.metrics);
    repetitions.push_back(std::move(rep));
  }
  return repetitions;
}

}  // namespace vt::motion
