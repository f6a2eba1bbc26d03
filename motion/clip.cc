#include "motion/clip.h"

#include <algorithm>
#include <cmath>

namespace vt::motion {

Clip::Clip(int joint_count, double fps, int frame_count)
    : fps_(fps),
      frame_count_(frame_count),
      joint_count_(joint_count),
      translations_(static_cast<size_t>(frame_count) * joint_count, Eigen::Vector3d::Zero()),
      rotations_(static_cast<size_t>(frame_count) * joint_count, Eigen::Quaterniond::Identity()) {}

Clip::Clip(const Skeleton& skeleton, double fps, int frame_count)
    : Clip(skeleton.joint_count(), fps, frame_count) {
  for (int f = 0; f < frame_count; ++f) {
    for (int j = 0; j < joint_count_; ++j) translation(f, j) = skeleton.rest_offset(j);
  }
}

void Clip::FramePose(int frame, LocalPose* pose) const {
  pose->Resize(joint_count_);
  frame = std::clamp(frame, 0, frame_count_ - 1);
  for (int j = 0; j < joint_count_; ++j) {
    pose->translations[j] = translation(frame, j);
    pose->rotations[j] = rotation(frame, j);
  }
}

void Clip::Sample(double time_s, LocalPose* pose) const {
  pose->Resize(joint_count_);
  const double position = std::clamp(time_s * fps_, 0.0, static_cast<double>(frame_count_ - 1));
  const int f0 = static_cast<int>(std::floor(position));
  const int f1 = std::min(f0 + 1, frame_count_ - 1);
  const double alpha = position - f0;
  for (int j = 0; j < joint_count_; ++j) {
    pose->translations[j] = (1.0 - alpha) * translation(f0, j) + alpha * translation(f1, j);
    pose->rotations[j] = rotation(f0, j).slerp(alpha, rotation(f1, j));
  }
}

Clip Clip::Slice(int first, int last) const {
  first = std::clamp(first, 0, frame_count_ - 1);
  last = std::clamp(last, first, frame_count_ - 1);
  Clip out;
  out.fps_ = fps_;
  out.joint_count_ = joint_count_;
  out.frame_count_ = last - first + 1;
  out.translations_.assign(translations_.begin() + Index(first, 0),
                           translations_.begin() + Index(last + 1, 0));
  out.rotations_.assign(rotations_.begin() + Index(first, 0),
                        rotations_.begin() + Index(last + 1, 0));
  return out;
}

}  // namespace vt::motion
