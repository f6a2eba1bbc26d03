// The exercise library: one folder per exercise under a library directory (shipped in
// config/exercises/), each holding `exercise.toml` and the therapist's demonstration. A program
// (config/daemon_config.h) names its exercises by folder name.
//
// exercise.toml keys (unknown keys are errors):
//   title               required, the text shown to the patient, 1..200 bytes
//   demonstration       required, file name of the recorded demonstration, BVH (.bvh) or
//                       skeleton-stream CSV (.csv), relative to the folder; must exist
//   correction_percent  optional, 0..100, default 0: how much the detected constraints are
//                       enforced on the demonstration (DESIGN.md, `vtherapist correct`)
//   note                optional side note for the clinician (not shown to the patient)
#pragma once

#include <string>
#include <vector>

#include "motion/result.h"

namespace vt::config {

// File name of an entry's description inside its folder.
inline constexpr char kExerciseFileName[] = "exercise.toml";

// One library entry, as read from <library>/<name>/exercise.toml.
struct ExerciseEntry {
  // The folder name, e.g. "shoulder-abduction-right".
  std::string name;
  // The entry's folder, absolute and normalised.
  std::string folder;
  // What the patient is shown.
  std::string title;
  // The demonstration file, absolute and normalised; it existed when the entry was loaded.
  std::string demonstration;
  // How much the detected constraints are enforced, percent in [0, 100].
  double correction_percent = 0.0;
  // A side note for the clinician; may be empty.
  std::string note;
};

// Whether `name` can name a library folder: not empty, not "." or "..", no '/' or '\\', no
// control characters. Says why not in `reason` (may be null).
bool IsValidExerciseName(const std::string& name, std::string* reason);

// Loads <library_dir>/<name>/exercise.toml. Errors carry that file and the key's line: a syntax
// error, an unknown key, a bad value, a missing demonstration file. A missing folder or
// exercise.toml is "no such file" on the path of exercise.toml. The first error (in file order)
// is returned; `all_errors` (may be null) receives every error found.
motion::Result<ExerciseEntry> LoadExerciseEntry(const std::string& library_dir,
                                                const std::string& name,
                                                std::vector<motion::Error>* all_errors = nullptr);

}  // namespace vt::config
