#include "motion/arm_detection.h"

#include <algorithm>

namespace vt::motion {
namespace {

double BoundingBoxDiagonal(std::span<const Eigen::Vector3d> points) {
  if (points.empty()) return 0;
  Eigen::Vector3d lo = points[0], hi = points[0];
  for (const auto& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return (hi - lo).norm();
}

}  // namespace

std::string_view MovingArmName(MovingArm arm) {
  switch (arm) {
    case MovingArm::kNone:
      return "none";
    case MovingArm::kLeft:
      return "left";
    case MovingArm::kRight:
      return "right";
    case MovingArm::kBoth:
      return "both";
  }
  return "none";
}

ArmDetection DetectMovingArm(std::span<const Eigen::Vector3d> left_wrist_rel_shoulder,
                             std::span<const Eigen::Vector3d> right_wrist_rel_shoulder,
                             const ArmDetectionOptions& options) {
  ArmDetection out;
  out.left_extent_m = BoundingBoxDiagonal(left_wrist_rel_shoulder);
  out.right_extent_m = BoundingBoxDiagonal(right_wrist_rel_shoulder);
  const double larger = std::max(out.left_extent_m, out.right_extent_m);
  const double smaller = std::min(out.left_extent_m, out.right_extent_m);
  if (larger < options.min_extent_m) {
    out.arm = MovingArm::kNone;
  } else if (smaller > options.both_ratio * larger) {
    out.arm = MovingArm::kBoth;
  } else {
    out.arm = out.left_extent_m > out.right_extent_m ? MovingArm::kLeft : MovingArm::kRight;
  }
  return out;
}

}  // namespace vt::motion
