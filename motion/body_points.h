// The few tracked points that compliance needs (paper §5): both shoulders, elbows and wrists and
// a spine point, from either side of the comparison: the therapist's model pose or a tracked
// patient's frame. Gathering them once per tick keeps the metrics independent of where the
// positions came from.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <span>
#include <string>

#include "motion/joint_roles.h"
#include "motion/pose.h"

namespace vt::motion {

enum class BodyPoint {
  kShoulderLeft,
  kElbowLeft,
  kWristLeft,
  kShoulderRight,
  kElbowRight,
  kWristRight,
  kSpineBase,  // SpineBase, or SpineMid when SpineBase is not tracked (body_relative.h)
  kCount
};
inline constexpr int kBodyPointCount = static_cast<int>(BodyPoint::kCount);

enum class Side { kLeft, kRight };
Side OppositeSide(Side side);
// The shoulder, elbow and wrist of `side`.
BodyPoint ShoulderOf(Side side);
BodyPoint ElbowOf(Side side);
BodyPoint WristOf(Side side);

// Positions in metres in one frame (a sensor frame or a character's model space) and whether
// each was seen.
struct BodyPoints {
  std::array<Eigen::Vector3d, kBodyPointCount> positions{};
  std::array<bool, kBodyPointCount> valid{};

  const Eigen::Vector3d& at(BodyPoint p) const { return positions[static_cast<int>(p)]; }
  bool has(BodyPoint p) const { return valid[static_cast<int>(p)]; }
  void set(BodyPoint p, const Eigen::Vector3d& position) {
    positions[static_cast<int>(p)] = position;
    valid[static_cast<int>(p)] = position.allFinite();
  }
  // Every point needed for body axes and the arm of `side`.
  bool HasArm(Side side) const;
};

// The joint indices of a skeleton that provide each point (from its roles: the pelvis for the
// spine point), -1 where none does.
std::array<int, kBodyPointCount> BodyPointJoints(const JointRoles& roles);

// The points of a model pose, through BodyPointJoints().
BodyPoints BodyPointsFromModel(const std::array<int, kBodyPointCount>& joints,
                               const ModelPose& pose);

// Where each point is among a tracked frame's joints, found by Kinect v2 name (SpineMid stands in
// for SpineBase when the frame has no SpineBase). Built once per body source.
class StreamBodyPoints {
 public:
  explicit StreamBodyPoints(std::span<const std::string> joint_names);
  // The points of one frame: positions and tracked flags in the joint order given at
  // construction (sizes must match it). Allocation-free.
  // `tracked` is 1 where the joint was tracked (SkeletonStream, hal::BodyFrame).
  BodyPoints Extract(std::span<const Eigen::Vector3d> positions,
                     std::span<const uint8_t> tracked) const;

 private:
  std::array<int, kBodyPointCount> columns_{};
  int spine_mid_column_ = -1;
};

}  // namespace vt::motion
