// Forward kinematics of a clip to a skeleton stream with Kinect v2 joint names: how a BVH
// exercise becomes the tracked-joint form that the compliance code and the CSV format use.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <span>

#include "motion/clip.h"
#include "motion/joint_roles.h"
#include "motion/skeleton.h"
#include "motion/skeleton_stream.h"

namespace vt::motion {

struct StreamExportOptions {
  // Where a character that does not already stand in front of the sensor is put: this far
  // (metres) in front of the sensor along +z, facing it, the sensor at its pelvis height.
  double sensor_distance_m = 2.5;
};

// A rigid placement of model space in the sensor frame: p' = rotation * (p - pivot) + target.
struct SensorPlacement {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d pivot = Eigen::Vector3d::Zero();
  Eigen::Vector3d target = Eigen::Vector3d::Zero();
  Eigen::Vector3d Apply(const Eigen::Vector3d& p) const { return rotation * (p - pivot) + target; }
};

// How to put a character whose joints are at `frame0` (model space, metres, one per skeleton
// joint) in front of the sensor: identity when it already faces the sensor (-z) at least 0.5 m
// in front of it; otherwise a turn about the vertical and a move so that it faces the sensor from
// `sensor_distance_m`, the sensor at its pelvis height.
SensorPlacement PlaceInFrontOfSensor(std::span<const Eigen::Vector3d> frame0,
                                     const JointRoles& roles,
                                     const StreamExportOptions& options = {});

// Model-space positions of every joint that plays a role with a Kinect name, in Kinect v2
// JointType order, one stream frame per clip frame (t = frame / fps). The model space is taken
// as the sensor frame when the character already faces the sensor (-z) at least 0.5 m in front
// of it, as a clip fitted from a stream does; otherwise the whole motion is turned about the
// vertical and moved so that frame 0 faces the sensor from `sensor_distance_m`.
SkeletonStream ExportSkeletonStream(const Skeleton& skeleton, const Clip& clip,
                                    const JointRoles& roles,
                                    const StreamExportOptions& options = {});

}  // namespace vt::motion
