// Fitting the upper-body model (vision/depth_upper_body.h) to a person's point cloud:
// - FitUpperBody: articulated point-to-capsule ICP of the whole body (Grest, Woetzel and Koch,
//   "Nonlinear body pose estimation from depth images", DAGM 2005; Ganapathi et al., "Real-time
//   human pose tracking from range data", ECCV 2012): each point is assigned to its nearest
//   capsule surface, each capsule's joints move to where its points say its axis is, then the
//   pose is projected back onto the bone lengths and joint limits (EnforceUpperBodyConstraints).
// - FitArm: the same for one arm alone, from several starting hypotheses, scored by the points it
//   leaves unexplained and by the free space it violates (the model's surface seen in front of
//   what the sensor sees, Ganapathi et al. 2012 §3), so that an arm that moved faster than ICP
//   follows, or fell into the torso, is found again.
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

#include "vision/depth_image.h"
#include "vision/depth_upper_body.h"

namespace vt::vision {

// What the fit compares the model with. The fit does not own the buffers.
struct DepthEvidence {
  // The person's points, metres, sensor frame.
  const std::vector<Eigen::Vector3f>* cloud = nullptr;
  // The depth frame and the person's mask (width * height, 1 = person) they came from; both
  // null when only the cloud is known (then free space is not checked).
  const DepthImage* image = nullptr;
  const std::vector<uint8_t>* mask = nullptr;
};

struct UpperBodyFitOptions {
  int iterations = 8;  // ICP iterations (>= 1).
  // Points farther than this from every capsule (metres) are not modelled (legs, noise).
  double outlier_distance_m = 0.10;
  // Rate in [0, 1] at which the segment lengths follow the fit (AdaptUpperBodyLengths).
  double length_rate = 0.02;
};

struct UpperBodyFitReport {
  // Fraction of the cloud within kFitInlierM of the model's surface, in [0, 1].
  double inlier_fraction = 0.0;
  // Points assigned to each capsule (UpperBodyCapsules order) in the final assignment.
  std::array<int, kUpperSegmentCount> support{};
};

inline constexpr double kFitInlierM = 0.03;
// Score (metres) by which a new arm hypothesis must beat the first one given to FitArm.
inline constexpr double kSwitchMarginM = 0.15;

// Fits the whole model to `evidence.cloud` from `pose`, in place.
void FitUpperBody(const DepthEvidence& evidence, const UpperBodyFitOptions& options,
                  UpperBodyPose* pose, UpperBodyFitReport* report);

// One arm's elbow and wrist (metres), a starting point for FitArm.
struct ArmHypothesis {
  Eigen::Vector3d elbow;
  Eigen::Vector3d wrist;
};

// Fits the arm of `shoulder` (kUpperShoulderL or R) from each of `hypotheses` with the rest of
// `pose` held, and keeps the best in `pose`; hypotheses[0] (where tracking left the arm) wins
// unless another scores better by kSwitchMarginM. Returns the best score (lower is better: metres
// of unexplained points plus free-space penalties).
double FitArm(const DepthEvidence& evidence, int shoulder,
              const std::vector<ArmHypothesis>& hypotheses, UpperBodyPose* pose);

// Lowers each shoulder, in 1 cm steps down the trunk (at most kMaxShoulderDropM), while the top
// of the girdle above it is seen against the background: ICP pulls a model toward the points
// but never out of the free space it wrongly fills, and a shoulder raised with its arm is left
// up there when the arm comes down. No-op without the image.
void SettleShouldersInSilhouette(const DepthEvidence& evidence, UpperBodyPose* pose);

inline constexpr double kMaxShoulderDropM = 0.10;

}  // namespace vt::vision
