// A patient's program: the exercises of a session in order, each with its sets, prescription
// (paper §4: amplitude, hold, wait, speed, repetitions), compliance thresholds and which
// adaptations are on (§5). It is written inline in the daemon's [program] table or kept in a
// program file of its own, one per patient (config/programs/*.toml), which [program] file names.
//
// Program file keys (unknown keys are errors; relative paths are resolved against the file):
//   patient_id   optional, 1..64 bytes: whose program it is (recorded with the session)
//   name         1..200 bytes, default "program": shown to the patient
//   language     optional language code ("de"): the patient's language for the screen and
//                the voice, replacing the unit's [kiosk] language
//   library      folder of the exercise library, default "exercises" next to the file
//   [patient]    optional: how the patient's avatar looks on the screen (issue #20): body =
//                one of the bodies of [render] bodies (default "male_average"), skin_tone =
//                "light" | "medium-light" (default) | "medium" | "medium-dark" | "dark". The
//                daemon's inline [program] takes the same keys as [program.patient].
//   [[exercise]] at least one, in order, with the keys of [[program.exercise]]
//                (config/daemon_config.h): exercise (required), sets, amplitude, hold_s,
//                wait_s, speed, repetitions, [exercise.compliance], [exercise.adaptation.*].
//                A prescription key left out takes the library entry's default prescription
//                (its exercise.toml [prescription]), else motion::Prescription's default.
#pragma once

#include <string>
#include <vector>

#include "base/result.h"
#include "config/exercise_library.h"
#include "motion/adaptation_settings.h"
#include "motion/compliance_settings.h"
#include "motion/parameterized_player.h"
#include "render/render_options.h"

namespace vt::config {

// One exercise of a program, with its prescription and thresholds.
struct ProgramExercise {
  // The library entry it names (its folder name is entry.name).
  ExerciseEntry entry;
  // How many times the prescribed repetitions are done, [1, 20].
  int sets = 1;
  motion::Prescription prescription;
  motion::ComplianceSettings compliance;
  motion::AdaptationSettings adaptation;
};

// What a patient does in a session: exercises in order.
struct ProgramConfig {
  // Shown to the patient and recorded with the session, 1..200 bytes.
  std::string name = "program";
  // The patient's language code ("de"); empty: the unit's ([kiosk] language).
  std::string language;
  // The exercise library's directory (absolute).
  std::string library;
  // At least one.
  std::vector<ProgramExercise> exercises;
  // The patient's avatar ([patient] body and skin_tone).
  std::string patient_body = std::string(render::kDefaultPatientBody);
  render::SkinTone patient_skin_tone = render::SkinTone::kMediumLight;
};

// A program file as read.
struct ProgramFile {
  // Empty when the file does not say.
  std::string patient_id;
  ProgramConfig program;
};

// Reads and validates the program file at `path` with the library entries it names. Errors
// carry the file (or the exercise.toml) and the key's line; the earliest is returned and
// `all_errors` (may be null) receives all of them in file order.
Result<ProgramFile> LoadProgramFile(const std::string& path,
                                    std::vector<Error>* all_errors = nullptr);

}  // namespace vt::config
