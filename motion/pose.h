// Poses: a skeleton's joints at one instant, in local (parent-relative) or model space.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

namespace vt::motion {

// Per-joint transforms relative to the parent joint: translation in metres in the parent's frame
// (for a root, in model space) and rotation as a unit quaternion. Indexed like the Skeleton.
struct LocalPose {
  std::vector<Eigen::Vector3d> translations;
  std::vector<Eigen::Quaterniond> rotations;

  void Resize(int joint_count) {
    translations.resize(joint_count, Eigen::Vector3d::Zero());
    rotations.resize(joint_count, Eigen::Quaterniond::Identity());
  }
};

// Per-joint positions (metres) and orientations in model space. Indexed like the Skeleton.
struct ModelPose {
  std::vector<Eigen::Vector3d> positions;
  std::vector<Eigen::Quaterniond> orientations;

  void Resize(int joint_count) {
    positions.resize(joint_count, Eigen::Vector3d::Zero());
    orientations.resize(joint_count, Eigen::Quaterniond::Identity());
  }
};

}  // namespace vt::motion
