#include "daemon/report/rom_target.h"

#include <cmath>
#include <utility>

#include "motion/parameterized_player.h"
#include "motion/range_of_motion.h"
#include "motion/therapist_arm.h"

namespace vt::daemon::report {

Result<double> RomTargets::PeakElevationDeg(const std::string& path, double amplitude) {
  auto found = loaded_.find(path);
  if (found == loaded_.end()) {
    auto make = [&]() -> Result<std::shared_ptr<Loaded>> {
      auto exercise = motion::LoadExercise(path);
      if (!exercise) return exercise.error();
      if (!exercise->analysis.parameterizable) {
        return Error{path, 0, "cannot be parameterized: " + exercise->analysis.reason};
      }
      auto target =
          motion::ExerciseTarget::Build(exercise->skeleton(), exercise->clip, exercise->analysis);
      if (!target) return Error{path, 0, target.error().reason};
      // Built in place: the target and players refer into the exercise, so it must not move.
      return std::make_shared<Loaded>(Loaded{std::move(*exercise), std::move(*target)});
    };
    found = loaded_.emplace(path, make()).first;
  }
  if (!found->second) return found->second.error();
  Loaded& loaded = **found->second;
  if (!(amplitude > 0 && amplitude <= 1)) {
    return Error{path, 0, "amplitude " + std::to_string(amplitude) + " outside (0, 1]"};
  }
  motion::Prescription once;
  once.amplitude = amplitude;
  auto player = motion::ParameterizedPlayer::Prepare(
      loaded.exercise.skeleton(), loaded.exercise.clip, loaded.exercise.analysis, once);
  if (!player) return Error{path, 0, player.error().reason};
  motion::TherapistArmSampler sampler(loaded.exercise.skeleton(), loaded.target);
  motion::RangeOfMotionTracker peak;
  const double step_s = 1.0 / kRomSampleRateHz;
  for (double t = 0; t <= player->duration() + step_s / 2; t += step_s) {
    if (auto arm = sampler.Sample(*player, t)) peak.Add(*arm);
  }
  if (peak.empty()) return Error{path, 0, "the demonstrated arm is never tracked"};
  return peak.peak().elevation_deg;
}

void AttachRomTargets(ReportData* data, RomTargets* targets) {
  for (SessionReport& session : data->sessions) {
    for (ExerciseReport& exercise : session.exercises) {
      const std::string& path = exercise.record.demonstration;
      auto prescribed = targets->PeakElevationDeg(path, exercise.record.prescription.amplitude);
      if (prescribed) {
        exercise.rom_target_deg = *prescribed;
        exercise.rom_target_note.clear();
      } else {
        exercise.rom_target_deg.reset();
        exercise.rom_target_note =
            "target range of motion unavailable: " + prescribed.error().Message();
      }
      for (RepetitionReport& rep : exercise.repetitions) {
        rep.played_rom_target_deg.reset();
        if (!prescribed) continue;
        if (auto played = targets->PeakElevationDeg(path, rep.record.parameters.amplitude)) {
          rep.played_rom_target_deg = *played;
        }
      }
    }
  }
}

}  // namespace vt::daemon::report
