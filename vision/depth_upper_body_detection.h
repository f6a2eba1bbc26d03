// Detection of the upper body in a person's point cloud, with no previous pose: the depth
// tracker's (re)initialisation, and the arm hypotheses it tries every frame.
// - Head at the top of the body's central column, the shoulder line where the torso's top
//   widens to both shoulders, the spine below it.
// - Each hand at the geodesic extremum of its arm: the point of the arm's region (off the torso,
//   head and legs) farthest from the shoulder along the surface (Plagemann, Ganapathi, Koller and
//   Thrun, "Real-time identification and localization of body parts from depth images", ICRA
//   2010; Baak et al., ICCV 2011), which follows a bent arm where the straight-line extremum
//   would cut across.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "vision/depth_upper_body.h"
#include "vision/depth_upper_body_fit.h"

namespace vt::vision {

// Places head, shoulders and spine from `cloud` (metres, sensor frame) with the lengths of
// `pose->lengths` (head_m is measured), and the arms hanging at rest. False when the cloud is too
// small or has no head-like top.
bool DetectTrunk(const std::vector<Eigen::Vector3f>& cloud, UpperBodyPose* pose);

// Candidates for the hand's surface point of the arm of `shoulder` (kUpperShoulderL or R) for a
// trunk already placed in `pose`: the geodesic extremum of the arm's region, its straight-line
// extremum (a hand cut off from the shoulder by holes, or by an upper arm seen end-on), and its
// point nearest the sensor (a hand reaching forward); each only where it lies farther than 25 cm
// from the shoulder. Empty for an arm hanging against the body.
std::vector<Eigen::Vector3d> FindHandCandidates(const std::vector<Eigen::Vector3f>& cloud,
                                                const UpperBodyPose& pose, int shoulder);

// Starting hypotheses for FitArm: the arm at rest, and when `hand` is given (a surface point of
// the hand), the wrist behind it with the elbow straight between or bent on the circle of
// elbows the segment lengths allow (down, outward, forward, up).
std::vector<ArmHypothesis> ArmHypothesesFromHand(const UpperBodyPose& pose, int shoulder,
                                                 const std::optional<Eigen::Vector3d>& hand);

}  // namespace vt::vision
