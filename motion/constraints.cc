#include "motion/constraints.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace vt::motion {
namespace {

using Eigen::Quaterniond;
using Eigen::Vector3d;

// The child's position in the frame of the joint's parent: the joint's translation plus its
// rotation applied to the child's offset. No forward kinematics needed.
Vector3d ChildInReference(const Clip& clip, int frame, int joint, int child) {
  return clip.translation(frame, joint) +
         clip.rotation(frame, joint) * clip.translation(frame, child);
}

int FirstChild(const Skeleton& skeleton, int joint) {
  const auto children = skeleton.Children(joint);
  return children.empty() ? -1 : children.front();
}

}  // namespace

BoneCloudFit FitBoneCloud(const Skeleton& skeleton, const Clip& clip, int joint, int first,
                          int last, const ConstraintDetectionOptions& options) {
  BoneCloudFit fit;
  const int child = FirstChild(skeleton, joint);
  first = std::clamp(first, 0, clip.frame_count() - 1);
  last = std::clamp(last, first, clip.frame_count() - 1);
  Constraint base;
  base.joint = joint;
  base.child = child;
  base.reference = skeleton.parent(joint);
  base.first_frame = first;
  base.last_frame = last;
  fit.point = fit.plane = base;
  fit.point.type = ConstraintType::kPoint;
  fit.plane.type = ConstraintType::kPlane;
  if (child < 0) return fit;

  const int count = last - first + 1;
  Vector3d mean = Vector3d::Zero();
  for (int f = first; f <= last; ++f) mean += ChildInReference(clip, f, joint, child);
  mean /= count;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  double squared = 0;
  for (int f = first; f <= last; ++f) {
    const Vector3d d = ChildInReference(clip, f, joint, child) - mean;
    covariance += d * d.transpose();
    squared += d.squaredNorm();
  }
  covariance /= count;
  fit.point.point = mean;
  fit.point.deviation_m = std::sqrt(squared / count);

  // PCA (§3.1): the plane holds the two eigenvectors of largest eigenvalue; its normal is the
  // third. Eigen sorts the eigenvalues of a self-adjoint matrix in increasing order.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> pca(covariance);
  const Vector3d lambda = pca.eigenvalues().cwiseMax(0.0);
  fit.plane.eigenvalues = Vector3d(lambda(2), lambda(1), lambda(0));
  fit.plane.point = mean;
  fit.plane.normal = pca.eigenvectors().col(0).normalized();
  double distance = 0;
  for (int f = first; f <= last; ++f) {
    distance += std::abs((ChildInReference(clip, f, joint, child) - mean).dot(fit.plane.normal));
  }
  fit.plane.deviation_m = distance / count;
  fit.point.eigenvalues = fit.plane.eigenvalues;
  fit.plane_valid = std::sqrt(lambda(2)) >= options.plane_min_spread_m &&
                    lambda(0) <= options.plane_max_flatness * lambda(1);
  return fit;
}

std::optional<Constraint> DetectConstraint(const Skeleton& skeleton, const Clip& clip, int joint,
                                           int first, int last,
                                           const ConstraintDetectionOptions& options) {
  const BoneCloudFit fit = FitBoneCloud(skeleton, clip, joint, first, last, options);
  if (fit.point.child < 0 || fit.point.reference < 0) return std::nullopt;
  if (fit.point.deviation_m < options.point_sigma_m) return fit.point;
  if (fit.plane_valid && fit.plane.deviation_m < options.plane_distance_m) return fit.plane;
  return std::nullopt;
}

Clip AlignConstraints(const Clip& clip, const std::vector<Constraint>& constraints,
                      double percent) {
  Clip out = clip;
  const double weight = std::clamp(percent, 0.0, 100.0) / 100.0;
  if (weight == 0.0) return out;
  for (const Constraint& c : constraints) {
    for (int f = c.first_frame; f <= c.last_frame && f < out.frame_count(); ++f) {
      const Vector3d origin = out.translation(f, c.joint);
      const Quaterniond q = out.rotation(f, c.joint);
      const Vector3d bone = q * out.translation(f, c.child);
      const double length = bone.norm();
      if (length < 1e-9) continue;
      Vector3d target;
      if (c.type == ConstraintType::kPoint) {
        target = c.point;
      } else {
        // The child moves on the sphere of radius `length` around the joint; aim at the point
        // of the sphere's circle on the plane nearest the child's projection onto the plane.
        const double offset = (origin - c.point).dot(c.normal);
        const Vector3d centre = origin - offset * c.normal;
        const double radius2 = length * length - offset * offset;
        const Vector3d child = origin + bone;
        const Vector3d projected = child - (child - c.point).dot(c.normal) * c.normal;
        const Vector3d in_plane = projected - centre;
        if (radius2 <= 0 || in_plane.norm() < 1e-9) {
          target = centre;
        } else {
          target = centre + std::sqrt(radius2) * in_plane.normalized();
        }
      }
      const Vector3d aim = target - origin;
      if (aim.norm() < 1e-9) continue;
      const Quaterniond aligned = Quaterniond::FromTwoVectors(bone, aim) * q;
      out.rotation(f, c.joint) = q.slerp(weight, aligned).normalized();
    }
  }
  return out;
}

double MeasureConstraintDeviation(const Clip& clip, const Constraint& c) {
  const int count = c.last_frame - c.first_frame + 1;
  if (c.type == ConstraintType::kPoint) {
    Vector3d mean = Vector3d::Zero();
    for (int f = c.first_frame; f <= c.last_frame; ++f) {
      mean += ChildInReference(clip, f, c.joint, c.child);
    }
    mean /= count;
    double squared = 0;
    for (int f = c.first_frame; f <= c.last_frame; ++f) {
      squared += (ChildInReference(clip, f, c.joint, c.child) - mean).squaredNorm();
    }
    return std::sqrt(squared / count);
  }
  double distance = 0;
  for (int f = c.first_frame; f <= c.last_frame; ++f) {
    distance += std::abs((ChildInReference(clip, f, c.joint, c.child) - c.point).dot(c.normal));
  }
  return distance / count;
}

}  // namespace vt::motion
