#include "daemon/core/analysis_json.h"

#include <string>

namespace vt::daemon {
namespace {

nlohmann::json Vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

nlohmann::json AnalysisJson(const motion::Skeleton& skeleton, const motion::ExerciseAnalysis& a) {
  using nlohmann::json;
  json out;
  out["frames"] = a.frames;
  out["fps"] = a.fps;
  out["duration_s"] = a.duration_s;
  out["arm"] = std::string(motion::MovingArmName(a.arm.arm));
  out["arm_extent_m"] = {{"left", a.arm.left_extent_m}, {"right", a.arm.right_extent_m}};
  out["effector"] = a.effector >= 0 ? json(skeleton.name(a.effector)) : json(nullptr);
  out["parameterizable"] = a.parameterizable;
  if (!a.parameterizable) out["reason"] = a.reason;
  out["amplitude_m"] = a.amplitude_m;
  if (a.parameterizable) {
    const int last = a.frames - 1;
    out["apex"] = {a.apex.apex1, a.apex.apex2};
    out["phases"] = {{"init", {0, a.apex.apex1}},
                     {"hold", a.apex.has_hold() ? json{a.apex.apex1, a.apex.apex2} : json(nullptr)},
                     {"return", {a.apex.apex2, last}}};
    out["init_path_m"] = a.init_path_m;
    out["return_path_m"] = a.return_path_m;
  } else {
    out["apex"] = nullptr;
    out["phases"] = nullptr;
  }
  json constraints = json::array();
  for (const auto& pc : a.constraints) {
    const motion::Constraint& c = pc.constraint;
    json item = {{"joint", skeleton.name(c.joint)},
                 {"child", skeleton.name(c.child)},
                 {"reference", skeleton.name(c.reference)},
                 {"type", c.type == motion::ConstraintType::kPoint ? "point" : "plane"},
                 {"phase", std::string(motion::ExercisePhaseName(pc.phase))},
                 {"frames", {c.first_frame, c.last_frame}},
                 {"deviation_m", c.deviation_m},
                 {"point", Vec(c.point)}};
    if (c.type == motion::ConstraintType::kPlane) item["normal"] = Vec(c.normal);
    constraints.push_back(item);
  }
  out["constraints"] = constraints;
  return out;
}

}  // namespace vt::daemon
