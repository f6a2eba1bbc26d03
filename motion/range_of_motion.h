// Shoulder range of motion from an arm's body-relative pose, in the terms a clinician reads
// (issue #4): the elevation of the upper arm and the plane it is raised in.
#pragma once

#include <string_view>

#include "motion/arm_pose.h"

namespace vt::motion {

struct ShoulderAngles {
  // Angle between the upper arm and straight down, degrees in [0, 180]: 0 hanging, 90
  // horizontal, 180 overhead.
  double elevation_deg = 0;
  // Plane of elevation, degrees in (-180, 180]: the upper arm's direction in the horizontal plane,
  // 0 straight out to the side (frontal plane: abduction), 90 straight forward (sagittal plane:
  // flexion), negative behind the body (extension).
  double plane_deg = 0;
};

ShoulderAngles MeasureShoulder(const ArmPose& arm);

// The clinical name of the plane: "extension" (below -20°), "abduction" (-20° to 20°),
// "scaption" (the scapular plane, 20° to 60°) or "flexion" (above 60°).
std::string_view ElevationPlaneName(double plane_deg);

// The largest elevation over a repetition and the plane it was reached in.
class RangeOfMotionTracker {
 public:
  void Reset() { *this = RangeOfMotionTracker(); }
  void Add(const ArmPose& arm);
  bool empty() const { return empty_; }
  // At the largest elevation seen; zeros when empty.
  const ShoulderAngles& peak() const { return peak_; }

 private:
  bool empty_ = true;
  ShoulderAngles peak_;
};

}  // namespace vt::motion
