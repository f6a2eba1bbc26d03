#include "motion/body_relative.h"

#include <Eigen/Geometry>
#include <cmath>
#include <string_view>

namespace vt::motion {
namespace {

// The position of the joint named `name` in `frame`, or nullopt when absent or untracked.
std::optional<Eigen::Vector3d> TrackedJoint(const SkeletonStream& stream, int frame,
                                            std::string_view name) {
  const int joint = stream.JointIndex(name);
  if (joint < 0 || !stream.is_tracked(frame, joint)) return std::nullopt;
  return stream.position(frame, joint);
}

}  // namespace

double ArmLength(const Eigen::Vector3d& shoulder, const Eigen::Vector3d& elbow,
                 const Eigen::Vector3d& wrist) {
  return (shoulder - elbow).norm() + (elbow - wrist).norm();
}

std::optional<BodyAxes> BodyAxesFromJoints(const Eigen::Vector3d& shoulder_left,
                                           const Eigen::Vector3d& shoulder_right,
                                           const Eigen::Vector3d& spine_base_or_mid,
                                           double arm_length_m) {
  if (!shoulder_left.allFinite() || !shoulder_right.allFinite() || !spine_base_or_mid.allFinite() ||
      !std::isfinite(arm_length_m) || !(arm_length_m > 0.0)) {
    return std::nullopt;
  }
  const Eigen::Vector3d mid_shoulder = 0.5 * (shoulder_left + shoulder_right);
  const Eigen::Vector3d up_raw = mid_shoulder - spine_base_or_mid;
  if (up_raw.norm() < kMinBodyAxisLengthM) return std::nullopt;
  const Eigen::Vector3d up = up_raw.normalized();
  const Eigen::Vector3d shoulder_line = shoulder_left - shoulder_right;
  const Eigen::Vector3d left_raw = shoulder_line - shoulder_line.dot(up) * up;
  if (left_raw.norm() < kMinBodyAxisLengthM) return std::nullopt;
  const Eigen::Vector3d left = left_raw.normalized();
  BodyAxes body;
  body.origin = mid_shoulder;
  body.axes.col(0) = left;
  body.axes.col(1) = up;
  body.axes.col(2) = left.cross(up);
  body.scale_m = arm_length_m;
  return body;
}

std::optional<BodyAxes> BodyAxesFromStreamFrame(const SkeletonStream& stream, int frame) {
  std::optional<Eigen::Vector3d> spine = TrackedJoint(stream, frame, "SpineBase");
  if (!spine) spine = TrackedJoint(stream, frame, "SpineMid");
  const auto shoulder_left = TrackedJoint(stream, frame, "ShoulderLeft");
  const auto elbow_left = TrackedJoint(stream, frame, "ElbowLeft");
  const auto wrist_left = TrackedJoint(stream, frame, "WristLeft");
  const auto shoulder_right = TrackedJoint(stream, frame, "ShoulderRight");
  const auto elbow_right = TrackedJoint(stream, frame, "ElbowRight");
  const auto wrist_right = TrackedJoint(stream, frame, "WristRight");
  if (!spine || !shoulder_left || !elbow_left || !wrist_left || !shoulder_right || !elbow_right ||
      !wrist_right) {
    return std::nullopt;
  }
  const double arm_length_m = 0.5 * (ArmLength(*shoulder_left, *elbow_left, *wrist_left) +
                                     ArmLength(*shoulder_right, *elbow_right, *wrist_right));
  return BodyAxesFromJoints(*shoulder_left, *shoulder_right, *spine, arm_length_m);
}

Eigen::Vector3d ToBodyRelative(const BodyAxes& body, const Eigen::Vector3d& p,
                               const Eigen::Vector3d& same_side_shoulder) {
  return body.axes.transpose() * (p - same_side_shoulder) / body.scale_m;
}

Eigen::Vector3d MirrorLeftRight(const Eigen::Vector3d& body_relative) {
  return {-body_relative.x(), body_relative.y(), body_relative.z()};
}

}  // namespace vt::motion
