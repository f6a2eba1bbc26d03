// Writes a library entry's exercise.toml (the format config/exercise_library.h reads), for
// entries made by demonstration (`vtherapist import`, `vtherapist record`, the unit's record
// mode). The demonstration and analysis files must already be in the entry's folder.
#pragma once

#include <string>

#include "base/result.h"
#include "config/exercise_library.h"

namespace vt::config {

// The text of `entry`'s exercise.toml: file names (not paths) for demonstration and analysis,
// every key LoadExerciseEntry reads, a comment header naming what made it.
std::string FormatExerciseEntry(const ExerciseEntry& entry, const std::string& made_by);

// Writes FormatExerciseEntry to `entry.folder`/exercise.toml through a temporary file renamed
// into place, so a crash leaves the old file or the new one, never half of one.
Status WriteExerciseEntry(const ExerciseEntry& entry, const std::string& made_by);

}  // namespace vt::config
