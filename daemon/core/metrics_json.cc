#include "daemon/core/metrics_json.h"

#include <string>

namespace vt::daemon {

nlohmann::json ViolationsJson(const motion::RepetitionMetrics& m) {
  nlohmann::json violations = nlohmann::json::array();
  for (const motion::ConstraintResult& c : m.constraints) {
    violations.push_back({{"joint", c.joint},
                          {"type", std::string(motion::ConstraintTypeName(c.type))},
                          {"reference", c.reference},
                          {"max_deviation_m", c.max_deviation_m},
                          {"violated_s", c.violated_s},
                          {"violated", c.violated},
                          {"reminder", c.reminder}});
  }
  return violations;
}

nlohmann::json MetricsJson(const motion::RepetitionMetrics& m) {
  auto rom = [](const motion::ShoulderAngles& a) {
    return nlohmann::json{{"elevation_deg", a.elevation_deg},
                          {"plane_deg", a.plane_deg},
                          {"plane", std::string(motion::ElevationPlaneName(a.plane_deg))}};
  };
  return {{"valid", m.valid},
          {"tracked_fraction", m.tracked_fraction},
          {"trajectory_m", m.trajectory_m},
          {"apex_m", m.apex_m},
          {"hold_m", m.hold_m},
          {"hold_completion", m.hold_completion},
          {"reached_amplitude", m.reached_amplitude},
          {"target_amplitude", m.target_amplitude},
          {"violations", ViolationsJson(m)},
          {"violation_count", m.violations},
          {"rom", rom(m.rom)},
          {"target_rom", rom(m.target_rom)},
          {"score", m.score},
          {"score_text", m.score_text}};
}

nlohmann::json ParametersJson(const motion::Prescription& p) {
  return {
      {"amplitude", p.amplitude}, {"hold_s", p.hold_s}, {"wait_s", p.wait_s}, {"speed", p.speed}};
}

nlohmann::json ChangesJson(const motion::AdaptationStep& step) {
  nlohmann::json changes = nlohmann::json::array();
  for (const motion::ParameterChange& c : step.changes) {
    changes.push_back({{"parameter", std::string(c.parameter)},
                       {"from", c.from},
                       {"to", c.to},
                       {"reason", c.reason}});
  }
  return changes;
}

}  // namespace vt::daemon
