// A clip: a skeleton's motion sampled at a constant frame rate.
//
// Each frame holds every joint's local translation (metres) and rotation (unit quaternion), the
// paper's M_i "vector containing the position and the joint angles" (§3). Joints whose
// translation is not animated keep their rest offset. The clip does not own or reference the
// skeleton; it only has to agree with it on the joint count and order.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "motion/pose.h"
#include "motion/skeleton.h"

namespace vt::motion {

class Clip {
 public:
  Clip() = default;
  // A clip of `frame_count` frames at `fps` (> 0) frames per second, every frame at the
  // skeleton's rest pose (rest offsets, identity rotations).
  Clip(const Skeleton& skeleton, double fps, int frame_count);
  // A clip of `frame_count` frames of `joint_count` joints at zero translation and identity
  // rotation, to be filled in by the caller.
  Clip(int joint_count, double fps, int frame_count);

  double fps() const { return fps_; }
  int frame_count() const { return frame_count_; }
  int joint_count() const { return joint_count_; }
  // Time of the last frame, seconds: (frame_count - 1) / fps; 0 for a clip of one frame.
  double duration() const { return frame_count_ > 1 ? (frame_count_ - 1) / fps_ : 0.0; }

  Eigen::Vector3d& translation(int frame, int joint) { return translations_[Index(frame, joint)]; }
  const Eigen::Vector3d& translation(int frame, int joint) const {
    return translations_[Index(frame, joint)];
  }
  Eigen::Quaterniond& rotation(int frame, int joint) { return rotations_[Index(frame, joint)]; }
  const Eigen::Quaterniond& rotation(int frame, int joint) const {
    return rotations_[Index(frame, joint)];
  }

  // Copies frame `frame` (clamped to the clip) into `pose`, resizing it if needed.
  void FramePose(int frame, LocalPose* pose) const;
  // Samples the clip at `time_s` seconds (clamped to [0, duration()]): translations are lerped
  // and rotations slerped between the two nearest frames. Allocates only if `pose` is too small.
  void Sample(double time_s, LocalPose* pose) const;

  // Keeps frames [first, last] (clamped) and drops the rest.
  Clip Slice(int first, int last) const;

 private:
  size_t Index(int frame, int joint) const {
    return static_cast<size_t>(frame) * joint_count_ + joint;
  }
  double fps_ = 30.0;
  int frame_count_ = 0;
  int joint_count_ = 0;
  std::vector<Eigen::Vector3d> translations_;
  std::vector<Eigen::Quaterniond> rotations_;
};

}  // namespace vt::motion
