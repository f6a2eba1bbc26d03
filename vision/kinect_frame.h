// One frame of the 25 Kinect v2 joints as the depth world passes it around: indexed by JointType
// (motion/kinect_joints.h, motion::kinect), each joint present or not. The posing (body_pose.h),
// the bodies' lengths (body_variation.h), the recordings' placement and the ground truth share it.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>

#include "motion/joint_roles.h"
#include "motion/pose.h"
#include "motion/skeleton_stream.h"

namespace vt::vision {

// An empty entry is a joint the frame does not have.
using KinectFrame = std::array<std::optional<Eigen::Vector3d>, 25>;

// Frame `frame` of `stream` as a KinectFrame (untracked joints, non-finite positions and
// non-Kinect columns left out).
KinectFrame KinectFrameOf(const motion::SkeletonStream& stream, int frame);

// The same from one frame's columns, as the body sources hand them over (names, positions and
// tracked flags of equal length; a shorter span ends the frame).
KinectFrame KinectFrameOf(std::span<const std::string> joint_names,
                          std::span<const Eigen::Vector3d> positions,
                          std::span<const uint8_t> tracked);

// The Kinect joints of a skeleton at `pose` (model space, one position per skeleton joint): each
// joint whose role has a Kinect name (motion::KinectNameForRole) at the position of the skeleton
// joint playing it. How the therapist's BVH pose poses a body.
KinectFrame KinectFrameOf(const motion::JointRoles& roles, const motion::ModelPose& pose);

// A skeleton stream of the 25 Kinect v2 joints (JointType order) with no frames yet.
motion::SkeletonStream EmptyKinectStream();

// Appends `frame` to `stream` (made by EmptyKinectStream) at `time_s`; absent joints are
// untracked.
void AppendKinectFrame(const KinectFrame& frame, double time_s, motion::SkeletonStream* stream);

}  // namespace vt::vision
