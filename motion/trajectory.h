// Joint trajectories expressed in the frame of an ancestor joint (paper §3.1: "the position in
// space of a specific joint with respect to a frame of reference F which can be placed at any
// ancestor joint in the skeleton structure").
#pragma once

#include <Eigen/Core>
#include <vector>

#include "base/result.h"
#include "motion/clip.h"
#include "motion/skeleton.h"

namespace vt::motion {

// Marker for "model space" as the reference frame.
inline constexpr int kModelSpace = -1;

// Positions (metres) of `joint` in every frame of `clip`, in the local frame of
// `reference_joint` (its position is the origin, its model orientation the axes), or in model
// space for kModelSpace. Errors when `reference_joint` is neither kModelSpace nor an ancestor of
// `joint`, or an index is out of range.
Result<std::vector<Eigen::Vector3d>> JointTrajectory(const Skeleton& skeleton, const Clip& clip,
                                                     int joint, int reference_joint);

}  // namespace vt::motion
