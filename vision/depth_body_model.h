// The capsule body that the depth synthesis renders and the depth tracker fits: the shapes and
// radii of an adult's upper and lower body around the Kinect v2 joints (motion/kinect_joints.h).
#pragma once

#include <Eigen/Core>
#include <vector>

namespace vt::vision {

// A capsule: the points within `radius` (metres) of the segment a-b (a == b gives a sphere).
struct Capsule {
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  double radius = 0.0;
};

// Radii, metres: roughly a 50th-percentile adult (anthropometric tables, e.g. NASA-STD-3000
// circumferences / 2 pi), so rendered silhouettes are as wide as a real person's.
inline constexpr double kTorsoRadiusM = 0.10;    // Each of the two torso capsules.
inline constexpr double kTorsoHalfGapM = 0.07;   // Lateral offset of each torso capsule's axis.
inline constexpr double kTorsoTopInsetM = 0.07;  // Torso capsules end this far below the neck.
inline constexpr double kGirdleRadiusM = 0.055;  // Shoulder to shoulder.
inline constexpr double kNeckRadiusM = 0.05;
inline constexpr double kHeadRadiusM = 0.095;  // Sphere about the Head joint.
inline constexpr double kUpperArmRadiusM = 0.045;
inline constexpr double kForearmRadiusM = 0.037;
inline constexpr double kHandRadiusM = 0.045;  // Sphere beyond the wrist.
inline constexpr double kHandOffsetM = 0.07;   // Hand centre from the wrist along the forearm.
inline constexpr double kPelvisRadiusM = 0.09;
inline constexpr double kThighRadiusM = 0.07;
inline constexpr double kShinRadiusM = 0.05;
inline constexpr double kFootRadiusM = 0.04;

// Distance (metres) from `p` to the capsule's surface: negative inside.
double CapsuleSignedDistance(const Capsule& capsule, const Eigen::Vector3d& p);

// The hand sphere's centre for an arm whose elbow and wrist are given (metres).
Eigen::Vector3d HandCentre(const Eigen::Vector3d& elbow, const Eigen::Vector3d& wrist);

// The torso's two capsules for a spine from `spine_base` up to `spine_shoulder` whose lateral
// direction (person's left to right, any length > 0) is `lateral`.
void TorsoCapsules(const Eigen::Vector3d& spine_base, const Eigen::Vector3d& spine_shoulder,
                   const Eigen::Vector3d& lateral, Capsule* left, Capsule* right);

}  // namespace vt::vision
