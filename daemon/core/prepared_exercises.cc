#include "daemon/core/prepared_exercises.h"

namespace vt::daemon {

Result<std::shared_ptr<const motion::PreparedExercise>> PreparedExercises::Get(
    const config::ExerciseEntry& entry) {
  const auto key = std::make_pair(entry.demonstration, entry.correction_percent);
  if (auto found = prepared_.find(key); found != prepared_.end()) return found->second;
  auto prepared = motion::PreparedExercise::Load(entry.demonstration, entry.correction_percent);
  if (!prepared) return prepared.error();
  prepared_.emplace(key, *prepared);
  return prepared;
}

}  // namespace vt::daemon
