// The range of motion a repetition asks for (issue #8, "range of motion per repetition against
// the target"): the store keeps the patient's peak shoulder elevation but not the therapist's, so
// it is recomputed from the exercise's demonstration, played as the daemon plays it.
#pragma once

#include <map>
#include <memory>
#include <string>

#include "base/result.h"
#include "daemon/report/report_model.h"
#include "motion/exercise.h"
#include "motion/exercise_target.h"

namespace vt::daemon::report {

// Rate the playback is sampled at to find its peak, Hz: the daemon's loop rate, so the peak is
// the one its compliance tracker saw (motion/compliance.h, target_rom).
inline constexpr double kRomSampleRateHz = 30.0;

// Loads each demonstration once and answers the therapist's peak shoulder elevation at an
// amplitude. Not thread-safe.
class RomTargets {
 public:
  // The peak elevation, degrees in [0, 180], of one repetition of the demonstration at `path`
  // played at `amplitude` in (0, 1] (hold, wait and speed do not change the posture reached). The
  // error says why it cannot be derived: the file is missing or malformed, or the motion cannot
  // be parameterized. The demonstration is taken as recorded: a clinician's constraint
  // correction (exercise.toml correction_percent) is not in the store and is not applied.
  Result<double> PeakElevationDeg(const std::string& path, double amplitude);

 private:
  struct Loaded {
    motion::Exercise exercise;
    motion::ExerciseTarget target;
  };
  // By path; a failed load is kept as its error so it is tried once.
  std::map<std::string, Result<std::shared_ptr<Loaded>>> loaded_;
};

// Fills every exercise's rom_target_deg (at the prescribed amplitude) and every repetition's
// played_rom_target_deg (at its adapted amplitude), or rom_target_note with the reason.
void AttachRomTargets(ReportData* data, RomTargets* targets);

}  // namespace vt::daemon::report
