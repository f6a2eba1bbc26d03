// Geometric constraints of an exercise (paper §3.1) and their alignment (§3.2).
//
// A constraint is about one bone: the joint whose rotation is constrained (`joint`, e.g. the
// elbow), the child it moves (`child`, e.g. the wrist), and the frame of reference: the
// constrained joint's parent (`reference`, e.g. the shoulder), an ancestor of the child (§3.1).
// The child's trajectory in that frame is the point cloud analysed. The child sits at a fixed
// offset from the joint, so the cloud lies on a sphere around it:
// - point constraint: the cloud stays near its mean μ (σ < α): the joint keeps one angle, as an
//   elbow held straight does (paper Fig. 2);
// - plane constraint: the cloud stays near a plane (mean distance < β): the joint moves in one
//   plane, as a shoulder does in abduction (Fig. 3).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "motion/clip.h"
#include "motion/skeleton.h"

namespace vt::motion {

enum class ConstraintType { kPoint, kPlane };
// "point" or "plane", as the metrics' JSON and the session store write it.
constexpr std::string_view ConstraintTypeName(ConstraintType type) {
  return type == ConstraintType::kPoint ? "point" : "plane";
}

struct Constraint {
  ConstraintType type = ConstraintType::kPoint;
  int joint = -1;      // the constrained joint (its rotation is aligned)
  int child = -1;      // the joint whose trajectory is analysed
  int reference = -1;  // the frame of reference: the constrained joint's parent
  // Frames the constraint was detected over, [first, last] (the whole motion or one phase).
  int first_frame = 0;
  int last_frame = 0;
  // In the reference joint's frame, metres: the mean point (point) or a point on the plane.
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  // The plane's unit normal (plane constraints), in the reference joint's frame.
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  // σ (RMS distance to the mean, point) or mean distance to the plane (plane), metres.
  double deviation_m = 0;
  // PCA eigenvalues of the cloud, largest first, m² (plane validation, §3.1).
  Eigen::Vector3d eigenvalues = Eigen::Vector3d::Zero();
};

struct ConstraintDetectionOptions {
  // α (§3.1): a point constraint when σ < α. Kinect jitters by about a centimetre at the wrist.
  double point_sigma_m = 0.03;
  // β (§3.1): a plane constraint when the mean distance to the plane is below it.
  double plane_distance_m = 0.02;
  // "The magnitude of λ is used to validate the plane" (§3.1): the cloud must spread at least
  // this far (metres, √λ₁) within the plane, or it is a point rather than a plane...
  double plane_min_spread_m = 0.05;
  // ...and be flat across it: λ₃ at most this fraction of λ₂, so the normal is well defined
  // (an arc of a circle qualifies; a noisy line or a blob does not).
  double plane_max_flatness = 0.25;
};

// Both fits of one bone's child cloud over clip frames [first, last] of a constant-rate clip:
// the point fit (mean, σ) and the plane fit (PCA), whether or not they pass the thresholds.
struct BoneCloudFit {
  Constraint point;
  Constraint plane;
  // √λ₁ ≥ plane_min_spread_m and λ₃ ≤ plane_max_flatness·λ₂: the cloud defines a plane.
  bool plane_valid = false;
};
BoneCloudFit FitBoneCloud(const Skeleton& skeleton, const Clip& clip, int joint, int first,
                          int last, const ConstraintDetectionOptions& options);

// The constraint on `joint` (which must have exactly one child in the skeleton, or its first
// child is used) over frames [first, last]: the point constraint if σ < α, else the plane
// constraint if it validates and its mean distance is below β, else nullopt.
std::optional<Constraint> DetectConstraint(const Skeleton& skeleton, const Clip& clip, int joint,
                                           int first, int last,
                                           const ConstraintDetectionOptions& options = {});

// Aligns `clip` with `constraints` at `percent` (0..100) (§3.2): in every frame of a
// constraint's range, the constrained joint's local rotation is slerped toward the rotation that
// puts the child on the constraint: toward the mean point (point constraint), or onto the plane
// at the point nearest its current position (plane constraint; the child moves on a sphere
// around the joint, so it is aimed at where that sphere meets the plane, the paper's projection
// made exact). The twist about the bone is kept. 0 % leaves the clip unchanged.
Clip AlignConstraints(const Clip& clip, const std::vector<Constraint>& constraints, double percent);

// σ and mean plane distance of a constraint's child trajectory in `clip`, for checking
// alignment: returns the deviation measured the way `constraint` defines it.
double MeasureConstraintDeviation(const Clip& clip, const Constraint& constraint);

}  // namespace vt::motion
