// Body-relative positions: joint positions expressed in a frame attached to the person, so that
// height, distance to the sensor and stance do not matter when a tracked patient is compared
// with the therapist's demonstration (paper §5: the compliance of the patient's end-effector with
// the demonstrated one drives the adaptation).
//
// Sensor frame, as in SkeletonStream: metres, x to the sensor's left, y up, z from the sensor
// toward the person. Body axes: the person's left, up and forward (right-handed, forward =
// left x up), so a person facing the sensor has left = -x, up = +y and forward = -z.
#pragma once

#include <Eigen/Core>
#include <optional>

#include "motion/skeleton_stream.h"

namespace vt::motion {

// A frame attached to the person at one instant.
struct BodyAxes {
  // The mid-shoulder point, metres, sensor frame.
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  // Orthonormal, determinant +1; columns: the person's left, up and forward, in the sensor frame.
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();
  // Arm length (shoulder-elbow + elbow-wrist), metres, > 0: body-relative positions are divided
  // by it, so 1 is one arm's length.
  double scale_m = 1.0;
};

// Shorter axes than this (metres) are degenerate: the shoulders coincide, the spine point is at
// the mid-shoulder point, or the shoulder line is parallel to the spine.
inline constexpr double kMinBodyAxisLengthM = 1e-3;

// Arm length, metres (>= 0): |shoulder - elbow| + |elbow - wrist|, positions in metres.
double ArmLength(const Eigen::Vector3d& shoulder, const Eigen::Vector3d& elbow,
                 const Eigen::Vector3d& wrist);

// Body axes from the shoulders and a spine point below them (SpineBase or SpineMid), metres,
// sensor frame. Origin: the mid-shoulder point; up: from `spine_base_or_mid` to the mid-shoulder
// point; left: shoulder_left - shoulder_right, orthogonalised against up; forward: left x up.
// `arm_length_m` becomes scale_m. nullopt when an input is not finite, up or the orthogonalised
// left is shorter than kMinBodyAxisLengthM, or arm_length_m is not > 0.
std::optional<BodyAxes> BodyAxesFromJoints(const Eigen::Vector3d& shoulder_left,
                                           const Eigen::Vector3d& shoulder_right,
                                           const Eigen::Vector3d& spine_base_or_mid,
                                           double arm_length_m);

// Body axes of frame `frame` (0-based, < frame_count()) of a Kinect-named stream: ShoulderLeft,
// ShoulderRight, SpineBase (SpineMid when SpineBase is absent or untracked), scale = mean of the
// two ArmLength()s (Shoulder, Elbow, Wrist of each side). nullopt when one of those joints is
// absent or untracked in that frame, or BodyAxesFromJoints() finds the frame degenerate.
std::optional<BodyAxes> BodyAxesFromStreamFrame(const SkeletonStream& stream, int frame);

// `p` relative to `same_side_shoulder` (both metres, sensor frame; e.g. WristLeft and
// ShoulderLeft), expressed in the body axes (components: left, up, forward) and divided by
// scale_m: dimensionless, in arm lengths, so a wrist is within about [-1, 1] on each axis.
Eigen::Vector3d ToBodyRelative(const BodyAxes& body, const Eigen::Vector3d& p,
                               const Eigen::Vector3d& same_side_shoulder);

// Mirror mode: a patient copying the therapist as in a mirror moves the opposite arm. Negates
// the left component of a body-relative position (same units as the input), so the therapist's
// left wrist relative to the left shoulder, mirrored, is comparable with the patient's right wrist
// relative to the right shoulder.
Eigen::Vector3d MirrorLeftRight(const Eigen::Vector3d& body_relative);

}  // namespace vt::motion
