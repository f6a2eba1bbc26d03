// Skeleton-stream frames as KinectFrames (kinect_frame.h).
#include "vision/kinect_frame.h"

#include <algorithm>
#include <cstdint>
#include <vector>

#include "motion/kinect_joints.h"

namespace vt::vision {

KinectFrame KinectFrameOf(const motion::SkeletonStream& stream, int frame) {
  const size_t n = stream.joint_names.size();
  const size_t first = static_cast<size_t>(frame) * n;  // frame-major (skeleton_stream.h)
  return KinectFrameOf(stream.joint_names,
                       std::span<const Eigen::Vector3d>(stream.positions).subspan(first, n),
                       std::span<const uint8_t>(stream.tracked).subspan(first, n));
}

KinectFrame KinectFrameOf(std::span<const std::string> joint_names,
                          std::span<const Eigen::Vector3d> positions,
                          std::span<const uint8_t> tracked) {
  KinectFrame out;
  const size_t n = std::min({joint_names.size(), positions.size(), tracked.size()});
  for (size_t j = 0; j < n; ++j) {
    const int kinect = motion::KinectJointIndex(joint_names[j]);
    if (kinect < 0 || tracked[j] == 0 || !positions[j].allFinite()) continue;
    out[static_cast<size_t>(kinect)] = positions[j];
  }
  return out;
}

KinectFrame KinectFrameOf(const motion::JointRoles& roles, const motion::ModelPose& pose) {
  KinectFrame out;
  for (int r = 0; r < motion::kJointRoleCount; ++r) {
    const auto role = static_cast<motion::JointRole>(r);
    const auto name = motion::KinectNameForRole(role);
    const int joint = roles.joint(role);
    if (!name || joint < 0 || static_cast<size_t>(joint) >= pose.positions.size()) continue;
    const int kinect = motion::KinectJointIndex(*name);
    const Eigen::Vector3d& p = pose.positions[static_cast<size_t>(joint)];
    if (kinect >= 0 && p.allFinite()) out[static_cast<size_t>(kinect)] = p;
  }
  return out;
}

motion::SkeletonStream EmptyKinectStream() {
  motion::SkeletonStream stream;
  stream.joint_names.assign(motion::kKinectJointNames.begin(), motion::kKinectJointNames.end());
  return stream;
}

void AppendKinectFrame(const KinectFrame& frame, double time_s, motion::SkeletonStream* stream) {
  std::vector<Eigen::Vector3d> positions(frame.size());
  std::vector<uint8_t> tracked(frame.size());
  for (size_t j = 0; j < frame.size(); ++j) {
    positions[j] = frame[j].value_or(Eigen::Vector3d::Zero());
    tracked[j] = frame[j] ? 1 : 0;
  }
  stream->AppendFrame(time_s, positions, tracked);
}

}  // namespace vt::vision
