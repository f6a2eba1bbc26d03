// Figures from poses: the virtual therapist from a skeleton and its model-space pose, the patient
// from the sensor's tracked joints. Each joint becomes a sphere and each bone a capsule, sized by
// what the joint is (motion::JointRole), so the figure reads as a person rather than stick lines.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <string>

#include "motion/joint_roles.h"
#include "motion/pose.h"
#include "motion/skeleton.h"
#include "motion/skeleton_stream.h"
#include "render/scene.h"

namespace vt::render {

struct FigureOptions {
  // Multiplies every joint radius, > 0 (e.g. 0.8 for a slimmer figure).
  double radius_scale = 1.0;
  // A leaf joint (BVH End Site and the like) closer than this to its parent (rest offset, metres)
  // is left out.
  double min_leaf_bone_m = 0.01;
};

// The sphere radius for a joint playing `role` at radius_scale 1, metres: about 0.1 for the head,
// 0.11 to 0.12 along the torso, 0.04 to 0.05 along the limbs, less for hands and feet.
double JointRadiusForRole(motion::JointRole role);

// The figure of `skeleton` at `pose` (model space, metres; skeleton.joint_count() positions).
// Bones follow the parent links. Joints at zero rest offset from their parent (the fitted
// skeleton's collar joints) and leaves shorter than options.min_leaf_bone_m are left out, their
// children hanging from the nearest joint kept. Joints keep the skeleton's order. `roles` gives
// the radii; a joint without a role takes its parent's radius (0.6 of it for a leaf).
FigureDrawable BuildFigure(const motion::Skeleton& skeleton, const motion::JointRoles& roles,
                           const motion::ModelPose& pose, Rgba colour,
                           const FigureOptions& options = {});
// As above, resolving the roles from the skeleton's joint names (motion::ResolveJointRoles).
FigureDrawable BuildFigure(const motion::Skeleton& skeleton, const motion::ModelPose& pose,
                           Rgba colour, const FigureOptions& options = {});

// The figure of tracked joints with Kinect v2 names (the patient, from the sensor): one entry per
// joint in `joint_names`, `positions` in metres (sensor frame), `tracked` non-zero where tracked.
// Untracked joints are left out, and so are their bones; bones follow motion::KinectJointParent.
// A name that is not a Kinect v2 name is drawn as a lone limb-sized sphere.
FigureDrawable BuildFigureFromStream(std::span<const std::string> joint_names,
                                     std::span<const Eigen::Vector3d> positions,
                                     std::span<const uint8_t> tracked, Rgba colour,
                                     const FigureOptions& options = {});
// Frame `frame` (0..frame_count()-1) of `stream`.
FigureDrawable BuildFigureFromStream(const motion::SkeletonStream& stream, int frame, Rgba colour,
                                     const FigureOptions& options = {});

}  // namespace vt::render
