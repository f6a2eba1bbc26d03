#include "daemon/report/report_model.h"

#include "motion/adaptation.h"

namespace vt::daemon::report {

std::string RomTargetNote(const ExerciseReport& exercise, int file_schema_version) {
  if (KnownDeg(exercise.record.target_rom_deg)) return {};
  if (file_schema_version < 4) {
    return "target range of motion unavailable: the session was stored before the loop kept it "
           "(schema version " +
           std::to_string(file_schema_version) + ")";
  }
  return "target range of motion unavailable: the demonstrated arm was never tracked";
}

std::vector<std::string> AdaptationLines(const RepetitionRecord& repetition) {
  std::vector<std::string> lines;
  if (!repetition.metrics.tracked) lines.push_back(motion::UntrackedLogLine(repetition.index));
  for (const AdaptationChangeRecord& change : repetition.adaptation) {
    // A line kept from an older database's text log has no parameter: the line is the reason.
    lines.push_back(change.parameter.empty() ? change.reason
                                             : motion::ChangeLogLine(change.parameter, change.from,
                                                                     change.to, change.reason));
  }
  return lines;
}

}  // namespace vt::daemon::report
