// A three-joint arm built in code, for the tests of the motion model's basics.
#pragma once

#include <Eigen/Geometry>
#include <numbers>

#include "motion/skeleton.h"

namespace vt::test {

// Shoulder (root, at the origin), a 0.3 m upper arm along +x to the elbow and a 0.25 m forearm
// along +x to the wrist.
inline motion::Skeleton ArmSkeleton() {
  motion::RawSkeleton raw;
  motion::RawJoint& shoulder = raw.roots.emplace_back();
  shoulder.name = "Shoulder";
  motion::RawJoint& elbow = shoulder.children.emplace_back();
  elbow.name = "Elbow";
  elbow.offset = {0.3, 0, 0};
  motion::RawJoint& wrist = elbow.children.emplace_back();
  wrist.name = "Wrist";
  wrist.offset = {0.25, 0, 0};
  return motion::BuildSkeleton(raw).value();
}

// A rotation of `degrees` about the z axis.
inline Eigen::Quaterniond AboutZ(double degrees) {
  return Eigen::Quaterniond(
      Eigen::AngleAxisd(degrees * std::numbers::pi / 180, Eigen::Vector3d::UnitZ()));
}

}  // namespace vt::test
