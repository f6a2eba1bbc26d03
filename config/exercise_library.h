// The exercise library: one folder per exercise under a library directory (shipped in
// config/exercises/), each holding `exercise.toml` and the therapist's demonstration. A program
// (config/daemon_config.h) names its exercises by folder name.
//
// exercise.toml keys (unknown keys are errors):
//   title               required, the text shown to the patient, 1..200 bytes
//   [titles]            optional, the title in other languages: language code = text, 1..200
//                       bytes each (de = "Heben Sie den rechten Arm seitlich an"); a language
//                       without one shows `title`
//   demonstration       required, file name of the recorded demonstration, BVH (.bvh) or
//                       skeleton-stream CSV (.csv), relative to the folder; must exist
//   demonstration_unit  optional, "m" | "cm" | "mm" | "in": the length unit of a BVH
//                       demonstration (a skeleton-stream CSV is in metres, so only "m" there);
//                       absent: guessed from the figure's size (motion/bvh.h)
//   correction_percent  optional, 0..100, default 0: how much the detected constraints are
//                       enforced on the demonstration (DESIGN.md, `vtherapist correct`)
//   note                optional side note for the clinician (not shown to the patient)
//   source              optional provenance: where the demonstration came from (a recording,
//                       a dataset file, "recorded on the unit 2026-12-14T09:30:00+01:00")
//   arm                 optional, "left" | "right" | "both" | "none": the moving arm found by
//                       the analysis when the entry was made (the analysis runs again on load)
//   analysis            optional, file name of the saved analysis (`vtherapist analyze --json`
//                       of the demonstration) relative to the folder; must exist
//   [prescription]      optional default prescription (paper §4): amplitude (0, 1], hold_s
//                       [0, 60], wait_s [0, 300], speed [0.1, 3], repetitions [1, 100]; a
//                       program takes it for the keys it leaves out
//   [compliance]        optional default thresholds, the keys of [program.exercise.compliance]
//   [[constraint]]      optional, the constraints detected when the entry was made (paper
//                       §3.1), for the clinician: joint, type ("point" | "plane"), reference,
//                       deviation_m (>= 0, the measured spread or distance)
#pragma once

#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "base/result.h"
#include "motion/compliance_settings.h"
#include "motion/parameterized_player.h"

namespace vt::config {

// File name of an entry's description inside its folder.
inline constexpr char kExerciseFileName[] = "exercise.toml";

// One library entry, as read from <library>/<name>/exercise.toml.
struct ExerciseEntry {
  // The folder name, e.g. "shoulder-abduction-right".
  std::string name;
  // The entry's folder, absolute and normalised.
  std::string folder;
  // What the patient is shown, and its translations by language code ([titles]).
  std::string title;
  std::map<std::string, std::string, std::less<>> titles;
  // The demonstration file, absolute and normalised; it existed when the entry was loaded.
  std::string demonstration;
  // The demonstration's length unit in metres (`demonstration_unit`, 0.01 for "cm"); 0 when the
  // entry does not say, and a BVH's unit is guessed. What motion::BvhReadOptions takes.
  double demonstration_metres_per_unit = 0.0;
  // How much the detected constraints are enforced, percent in [0, 100].
  double correction_percent = 0.0;
  // A side note for the clinician; may be empty.
  std::string note;
  // Provenance; may be empty.
  std::string source;
  // The moving arm recorded with the entry ("left", "right", "both", "none"); may be empty.
  std::string arm;
  // The saved analysis file, absolute; empty when the entry has none.
  std::string analysis;
  // The entry's default prescription and thresholds.
  motion::Prescription prescription;
  motion::ComplianceSettings compliance;
  // The constraints recorded with the entry.
  struct Constraint {
    std::string joint;
    std::string type;  // "point" or "plane"
    std::string reference;
    double deviation_m = 0;
  };
  std::vector<Constraint> constraints;
};

// Whether `name` can name a library folder: not empty, not "." or "..", no '/' or '\\', no
// control characters. Says why not in `reason` (may be null).
bool IsValidExerciseName(const std::string& name, std::string* reason);

// Loads <library_dir>/<name>/exercise.toml. Errors carry that file and the key's line: a syntax
// error, an unknown key, a bad value, a missing demonstration file. A missing folder or
// exercise.toml is "no such file" on the path of exercise.toml. The first error (in file order)
// is returned; `all_errors` (may be null) receives every error found.
Result<ExerciseEntry> LoadExerciseEntry(const std::string& library_dir, const std::string& name,
                                        std::vector<Error>* all_errors = nullptr);

// The title of `entry` in `language` ("de-ch" takes "de" when it has no title of its own),
// else its `title`.
const std::string& ExerciseTitle(const ExerciseEntry& entry, std::string_view language);

}  // namespace vt::config
