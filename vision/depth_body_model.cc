#include "vision/depth_body_model.h"

#include <algorithm>

namespace vt::vision {

double CapsuleSignedDistance(const Capsule& capsule, const Eigen::Vector3d& p) {
  const Eigen::Vector3d ab = capsule.b - capsule.a;
  const double length2 = ab.squaredNorm();
  const double t = length2 > 1e-12 ? std::clamp((p - capsule.a).dot(ab) / length2, 0.0, 1.0) : 0.0;
  return (p - (capsule.a + t * ab)).norm() - capsule.radius;
}

Eigen::Vector3d HandCentre(const Eigen::Vector3d& elbow, const Eigen::Vector3d& wrist) {
  const Eigen::Vector3d forearm = wrist - elbow;
  const double length = forearm.norm();
  if (length < 1e-6) return wrist;
  return wrist + forearm / length * kHandOffsetM;
}

void TorsoCapsules(const Eigen::Vector3d& spine_base, const Eigen::Vector3d& spine_shoulder,
                   const Eigen::Vector3d& lateral, Capsule* left, Capsule* right) {
  Eigen::Vector3d up = spine_shoulder - spine_base;
  const double spine_length = up.norm();
  up = spine_length > 1e-6 ? Eigen::Vector3d(up / spine_length) : Eigen::Vector3d::UnitY();
  // The lateral axis made perpendicular to the spine, so the torso is not sheared.
  Eigen::Vector3d side = lateral - lateral.dot(up) * up;
  side = side.norm() > 1e-6 ? Eigen::Vector3d(side.normalized()) : Eigen::Vector3d::UnitX();
  const Eigen::Vector3d top = spine_shoulder - up * std::min(kTorsoTopInsetM, 0.5 * spine_length);
  left->a = spine_base - side * kTorsoHalfGapM;
  left->b = top - side * kTorsoHalfGapM;
  right->a = spine_base + side * kTorsoHalfGapM;
  right->b = top + side * kTorsoHalfGapM;
  left->radius = right->radius = kTorsoRadiusM;
}

}  // namespace vt::vision
