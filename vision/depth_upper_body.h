// The upper-body model the depth tracker fits: nine joints, the segment lengths between them, and
// the capsules (vision/depth_body_model.h, the shapes the depth synthesis renders) they carry.
// Shared by the detector (depth_upper_body_detection.h), the fit (depth_upper_body_fit.h) and the
// tracker (depth_tracker.h).
#pragma once

#include <Eigen/Core>
#include <array>

#include "vision/depth_body_model.h"

namespace vt::vision {

// The fitted joints. Left/Right are the person's sides; the person's right is the sensor's left
// (+x, DESIGN.md).
enum UpperBodyJoint {
  kUpperBase,  // SpineBase.
  kUpperTop,   // SpineShoulder.
  kUpperHead,  // Head (the head sphere's centre).
  kUpperShoulderL,
  kUpperElbowL,
  kUpperWristL,
  kUpperShoulderR,
  kUpperElbowR,
  kUpperWristR,
  kUpperJointCount
};

// Segment lengths, metres. Start at adult averages (Kinect-joint distances of the recordings in
// ../shared/data) and adapt to the person while tracked, within the ranges of AdaptLengths.
struct UpperBodyLengths {
  double spine_m = 0.50;       // SpineBase to SpineShoulder.
  double top_offset_m = 0.04;  // Shoulder centre up to SpineShoulder (along the spine).
  double top_back_m = 0.02;    // Shoulder centre back to SpineShoulder (away from the chest).
  double head_m = 0.15;        // SpineShoulder to the head's centre.
  double shoulder_m = 0.17;    // Shoulder centre to each shoulder.
  double upper_arm_m = 0.25;   // Shoulder to elbow (both arms).
  double forearm_m = 0.22;     // Elbow to wrist (both arms).
};

struct UpperBodyPose {
  std::array<Eigen::Vector3d, kUpperJointCount> joints{};  // Metres, sensor frame.
  UpperBodyLengths lengths;
};

// The arm whose shoulder is `shoulder` (kUpperShoulderL or kUpperShoulderR): elbow and wrist
// follow it in the joint order.
inline constexpr int ElbowOf(int shoulder) { return shoulder + 1; }
inline constexpr int WristOf(int shoulder) { return shoulder + 2; }

// The model's capsules, in this order: two torso halves, girdle, neck, head, then per arm (left,
// right) upper arm, forearm, hand.
inline constexpr int kUpperSegmentCount = 11;
inline constexpr int kTorsoSegmentCount = 2;
inline constexpr int kFirstArmSegment = 5;  // Left arm's upper arm; the right's starts 3 later.
std::array<Capsule, kUpperSegmentCount> UpperBodyCapsules(const UpperBodyPose& pose);

// The joints each capsule of UpperBodyCapsules hangs on (its ends; for the head and the hands
// both are the one joint that carries the sphere).
inline constexpr std::array<std::array<int, 2>, kUpperSegmentCount> kUpperSegmentJoints = {{
    {kUpperBase, kUpperTop},
    {kUpperBase, kUpperTop},
    {kUpperShoulderL, kUpperShoulderR},
    {kUpperTop, kUpperHead},
    {kUpperHead, kUpperHead},
    {kUpperShoulderL, kUpperElbowL},
    {kUpperElbowL, kUpperWristL},
    {kUpperWristL, kUpperWristL},
    {kUpperShoulderR, kUpperElbowR},
    {kUpperElbowR, kUpperWristR},
    {kUpperWristR, kUpperWristR},
}};

// The three capsules of one arm (upper arm, forearm, hand) for shoulder, elbow and wrist.
std::array<Capsule, 3> ArmCapsules(const Eigen::Vector3d& shoulder, const Eigen::Vector3d& elbow,
                                   const Eigen::Vector3d& wrist);

// The trunk's unit up axis (SpineBase to SpineShoulder), +y when degenerate.
Eigen::Vector3d TrunkUp(const UpperBodyPose& pose);

// Projects `pose` onto the model's constraints (position-based, as in Müller et al., "Position
// Based Dynamics", 2007): a rigid shoulder line, the spine top above its centre, the segment
// lengths of `pose.lengths`, the trunk's lean (<= kMaxTrunkLeanDeg), the shoulder line's tilt
// (<= kMaxShoulderTiltDeg) and the elbow's limit (flexion <= kMaxElbowFlexionDeg).
void EnforceUpperBodyConstraints(UpperBodyPose* pose);

// Moves `pose.lengths` toward the distances of its current joints by `rate` in [0, 1], within
// adult ranges (1st-99th percentile, widened for how each dataset places its joints).
void AdaptUpperBodyLengths(double rate, UpperBodyPose* pose);

inline constexpr double kMaxElbowFlexionDeg = 150.0;  // Anatomical range (AAOS: 0-150 deg).
// Largest lean of the trunk from the sensor's up, degrees: upright standing or sitting, plus the
// sensor's tilt.
inline constexpr double kMaxTrunkLeanDeg = 25.0;
// Largest tilt of the shoulder line from square to the trunk, degrees.
inline constexpr double kMaxShoulderTiltDeg = 20.0;

// The closest point of segment a-b to p, as the parameter t in [0, 1] (0 when a == b).
double ClosestSegmentParameter(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                               const Eigen::Vector3d& p);

// `v` scaled to unit length, or `fallback` when `v` is (nearly) zero.
Eigen::Vector3d Normalised(const Eigen::Vector3d& v, const Eigen::Vector3d& fallback);

}  // namespace vt::vision
