#include "config/patient_profile_file.h"

#include <cstdint>
#include <filesystem>
#include <limits>

#include "config/error_log.h"
#include "config/toml_reader.h"

namespace vt::config {

Result<motion::PatientProfile> LoadPatientProfile(const std::string& path,
                                                  std::vector<Error>* all_errors) {
  using motion::SimulatedArm;
  using motion::SimulatedConstraintError;
  ErrorLog log;
  motion::PatientProfile profile;
  Result<TomlDocument> document = ParseTomlFile(path);
  if (!document) {
    log.Add(document.error(), document.error().line);
    return log.Conclude(std::move(profile), all_errors);
  }
  // A file that does not name its patient is named after itself: "tremor.toml" is "tremor",
  // which says more in a log than the struct's "healthy".
  profile.name = std::filesystem::path(path).stem().string();

  TableReader root(document->root, "", *document, &log);
  root.String("name", &profile.name, false, 100);
  root.Number("reachable_fraction", Range::OpenClosed(0, 1), &profile.reachable_fraction);
  root.Number("hold_endurance_s", Range::Closed(0, 1e9), &profile.hold_endurance_s);
  root.Number("fatigue_s_per_rep", Range::Closed(0, 600), &profile.fatigue_s_per_rep);
  root.Number("sag_fraction", Range::Closed(0, 1), &profile.sag_fraction);
  root.Number("lag_s", Range::Closed(0, 10), &profile.lag_s);
  root.Number("speed_fraction", Range::OpenClosed(0, 1), &profile.speed_fraction);
  root.Number("tremor_m", Range::Closed(0, 0.2), &profile.tremor_m);
  root.Number("tremor_hz", Range::Closed(0, 30), &profile.tremor_hz);
  root.Number("jitter_m", Range::Closed(0, 0.1), &profile.jitter_m);
  root.Choice("constraint_error",
              {{"none", SimulatedConstraintError::kNone},
               {"bent-elbow", SimulatedConstraintError::kBentElbow}},
              &profile.constraint_error);
  root.Number("elbow_bend_deg", Range::Closed(0, 150), &profile.elbow_bend_deg);
  root.Choice("arm",
              {{"same", SimulatedArm::kSame},
               {"left", SimulatedArm::kLeft},
               {"right", SimulatedArm::kRight}},
              &profile.arm);
  root.Bool("mirrors", &profile.mirrors);
  root.Integer("seed", 0, std::numeric_limits<int64_t>::max(), &profile.seed);
  root.Finish();
  return log.Conclude(std::move(profile), all_errors);
}

}  // namespace vt::config
