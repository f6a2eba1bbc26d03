// Forward kinematics: local joint transforms to model-space positions and orientations.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "motion/clip.h"
#include "motion/pose.h"
#include "motion/skeleton.h"

namespace vt::motion {

// Converts `local` into model space in one forward loop over the depth-first joint order.
// `local` must have skeleton.joint_count() joints; `model` is resized if needed (no allocation
// when it already has the right size).
void LocalToModel(const Skeleton& skeleton, const LocalPose& local, ModelPose* model);

// Model-space positions of every joint in every frame of `clip`, frame-major:
// result[frame * joint_count + joint], metres.
std::vector<Eigen::Vector3d> ClipModelPositions(const Skeleton& skeleton, const Clip& clip);

}  // namespace vt::motion
