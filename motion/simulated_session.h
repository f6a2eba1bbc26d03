// The adaptation loop of paper §5 run against a simulated patient, as fast as it computes: each
// repetition is played at the current parameters, the patient's frames are measured tick by tick,
// and the metrics decide the next repetition's parameters. What `vtherapist simulate` prints and
// what the tests check the policies against; the daemon runs the same steps against a clock.
#pragma once

#include <functional>
#include <vector>

#include "base/result.h"
#include "motion/adaptation.h"
#include "motion/clip.h"
#include "motion/compliance.h"
#include "motion/exercise_analysis.h"
#include "motion/parameterized_player.h"
#include "motion/patient_profile.h"
#include "motion/simulated_patient.h"
#include "motion/skeleton.h"

namespace vt::motion {

struct SimulationOptions {
  Prescription prescription;  // its repetitions are how many are run
  ComplianceSettings compliance;
  AdaptationSettings adaptation;
  double tick_hz = 30;  // the loop's rate, > 0
  // Called before each repetition (0-based index) with the patient, e.g. to lift a limit.
  std::function<void(int, SimulatedPatient&)> before_repetition;
};

struct SimulatedRepetition {
  Prescription parameters;  // the parameters it was played with
  RepetitionMetrics metrics;
  AdaptationStep adaptation;  // what its metrics changed for the next one
  double start_s = 0;         // simulated time it started
};

// Runs options.prescription.repetitions repetitions of the exercise `clip` (constant rate) of
// `skeleton`, analysed as `analysis`, against a patient with `profile`. Errors when the
// exercise cannot be played, the prescription or profile is invalid, or tick_hz is not > 0.
Result<std::vector<SimulatedRepetition>> SimulateAdaptation(const Skeleton& skeleton,
                                                            const Clip& clip,
                                                            const ExerciseAnalysis& analysis,
                                                            const PatientProfile& profile,
                                                            const SimulationOptions& options);

}  // namespace vt::motion
