// Which arm an exercise moves (paper §3.3), from the bounding boxes of the wrist trajectories.
#pragma once

#include <Eigen/Core>
#include <span>
#include <string_view>

namespace vt::motion {

enum class MovingArm { kNone, kLeft, kRight, kBoth };

// "none", "left", "right" or "both".
std::string_view MovingArmName(MovingArm arm);

struct ArmDetectionOptions {
  // An arm moves when the diagonal of its wrist's bounding box exceeds this (metres).
  double min_extent_m = 0.10;
  // Both arms move when the smaller extent is more than this fraction of the larger. On the real
  // recordings in shared/data the one-armed exercises reach at most 0.63 (UI-PRMD m08, whose
  // far arm Kinect loses behind the body) and the two-armed ones at least 0.86: 0.75 splits
  // the gap.
  double both_ratio = 0.75;
};

struct ArmDetection {
  MovingArm arm = MovingArm::kNone;
  // Bounding-box diagonals of each wrist's trajectory, metres.
  double left_extent_m = 0;
  double right_extent_m = 0;
};

// §3.3 uses the wrists' global trajectories; here each wrist is taken relative to its own
// shoulder (an ancestor frame, §3.1, translated only), so that the trunk swaying or the person
// stepping does not make a still arm look as if it moved. The trajectories should be smoothed.
ArmDetection DetectMovingArm(std::span<const Eigen::Vector3d> left_wrist_rel_shoulder,
                             std::span<const Eigen::Vector3d> right_wrist_rel_shoulder,
                             const ArmDetectionOptions& options = {});

}  // namespace vt::motion
