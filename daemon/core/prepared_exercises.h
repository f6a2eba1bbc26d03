// The program's exercises, each prepared once (motion::PreparedExercise: loaded, corrected,
// analysed, its target built) and shared read-only by the loop's runner and the simulated
// patient. The service clears it when a reloaded configuration takes effect, so an edited
// library entry is read again; a load that failed is tried again at the next use.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <utility>

#include "base/result.h"
#include "config/exercise_library.h"
#include "motion/prepared_exercise.h"

namespace vt::daemon {

class PreparedExercises {
 public:
  // `entry`'s demonstration with its correction, prepared at the first call. Errors as
  // motion::PreparedExercise::Load.
  Result<std::shared_ptr<const motion::PreparedExercise>> Get(const config::ExerciseEntry& entry);

  void Clear() { prepared_.clear(); }
  size_t size() const { return prepared_.size(); }

 private:
  std::map<std::pair<std::string, double>, std::shared_ptr<const motion::PreparedExercise>>
      prepared_;
};

}  // namespace vt::daemon
