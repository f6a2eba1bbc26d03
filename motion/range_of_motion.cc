#include "motion/range_of_motion.h"

#include <algorithm>
#include <cmath>

namespace vt::motion {

namespace {
constexpr double kDegPerRad = 180.0 / M_PI;
}  // namespace

ShoulderAngles MeasureShoulder(const ArmPose& arm) {
  ShoulderAngles angles;
  const double length = arm.elbow.norm();
  if (!(length > 0)) return angles;
  const Eigen::Vector3d u = arm.elbow / length;
  // Body axes: x the person's left, y up, z forward. Outward is +x for the left arm.
  angles.elevation_deg = std::acos(std::clamp(-u.y(), -1.0, 1.0)) * kDegPerRad;
  const double outward = arm.side == Side::kLeft ? u.x() : -u.x();
  angles.plane_deg = std::atan2(u.z(), outward) * kDegPerRad;
  return angles;
}

std::string_view ElevationPlaneName(double plane_deg) {
  if (plane_deg < -20) return "extension";
  if (plane_deg <= 20) return "abduction";
  if (plane_deg <= 60) return "scaption";
  return "flexion";
}

void RangeOfMotionTracker::Add(const ArmPose& arm) {
  const ShoulderAngles angles = MeasureShoulder(arm);
  if (empty_ || angles.elevation_deg > peak_.elevation_deg) peak_ = angles;
  empty_ = false;
}

}  // namespace vt::motion
