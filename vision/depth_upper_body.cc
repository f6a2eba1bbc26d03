#include "vision/depth_upper_body.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace vt::vision {
namespace {

// `child` moved to `length` from `parent`, keeping its direction.
Eigen::Vector3d AtLength(const Eigen::Vector3d& parent, const Eigen::Vector3d& child, double length,
                         const Eigen::Vector3d& fallback_dir) {
  return parent + Normalised(child - parent, fallback_dir) * length;
}

// The forearm direction `forearm` (unit) turned toward the upper arm direction `upper` (unit) so
// that the elbow bends at most kMaxElbowFlexionDeg.
Eigen::Vector3d LimitElbow(const Eigen::Vector3d& upper, const Eigen::Vector3d& forearm) {
  const double max_flexion = kMaxElbowFlexionDeg * M_PI / 180.0;
  const double flexion = std::acos(std::clamp(upper.dot(forearm), -1.0, 1.0));
  if (flexion <= max_flexion) return forearm;
  Eigen::Vector3d axis = upper.cross(forearm);
  if (axis.norm() < 1e-9) axis = upper.unitOrthogonal();
  return Eigen::AngleAxisd(max_flexion, axis.normalized()) * upper;
}

}  // namespace

double ClosestSegmentParameter(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                               const Eigen::Vector3d& p) {
  const Eigen::Vector3d ab = b - a;
  const double length2 = ab.squaredNorm();
  return length2 > 1e-12 ? std::clamp((p - a).dot(ab) / length2, 0.0, 1.0) : 0.0;
}

Eigen::Vector3d Normalised(const Eigen::Vector3d& v, const Eigen::Vector3d& fallback) {
  const double n = v.norm();
  return n > 1e-9 ? Eigen::Vector3d(v / n) : fallback;
}

std::array<Capsule, 3> ArmCapsules(const Eigen::Vector3d& shoulder, const Eigen::Vector3d& elbow,
                                   const Eigen::Vector3d& wrist) {
  const Eigen::Vector3d hand = HandCentre(elbow, wrist);
  return {Capsule{shoulder, elbow, kUpperArmRadiusM}, Capsule{elbow, wrist, kForearmRadiusM},
          Capsule{hand, hand, kHandRadiusM}};
}

Eigen::Vector3d TrunkUp(const UpperBodyPose& pose) {
  return Normalised(pose.joints[kUpperTop] - pose.joints[kUpperBase], Eigen::Vector3d::UnitY());
}

std::array<Capsule, kUpperSegmentCount> UpperBodyCapsules(const UpperBodyPose& pose) {
  const auto& j = pose.joints;
  std::array<Capsule, kUpperSegmentCount> out;
  TorsoCapsules(j[kUpperBase], j[kUpperTop], j[kUpperShoulderR] - j[kUpperShoulderL], &out[0],
                &out[1]);
  out[2] = {j[kUpperShoulderL], j[kUpperShoulderR], kGirdleRadiusM};
  out[3] = {j[kUpperTop], j[kUpperHead], kNeckRadiusM};
  out[4] = {j[kUpperHead], j[kUpperHead], kHeadRadiusM};
  for (const int shoulder : {kUpperShoulderL, kUpperShoulderR}) {
    const auto arm = ArmCapsules(j[shoulder], j[ElbowOf(shoulder)], j[WristOf(shoulder)]);
    const int first = kFirstArmSegment + (shoulder == kUpperShoulderL ? 0 : 3);
    std::copy(arm.begin(), arm.end(), out.begin() + first);
  }
  return out;
}

void EnforceUpperBodyConstraints(UpperBodyPose* pose) {
  const Eigen::Vector3d up = Eigen::Vector3d::UnitY();
  auto& j = pose->joints;
  const UpperBodyLengths& len = pose->lengths;
  // The trunk stands or sits upright in these exercises: its lean from the sensor's up is kept
  // within kMaxTrunkLeanDeg, so that an arm's points beside the hip cannot tip it over.
  Eigen::Vector3d axis = Normalised(j[kUpperTop] - j[kUpperBase], up);
  const double max_lean = kMaxTrunkLeanDeg * M_PI / 180.0;
  if (axis.dot(up) < std::cos(max_lean)) {
    const Eigen::Vector3d tilt = Normalised(up.cross(axis), Eigen::Vector3d::UnitX());
    axis = Eigen::AngleAxisd(max_lean, tilt) * up;
  }
  // Shoulders: a rigid line of fixed width, held to the spine top by the offsets of `len`. The
  // line's centre is the mean of where the shoulders and where the spine top place it: the
  // girdle and arms see the shoulders, the top of the torso (the larger surface) sees the top.
  Eigen::Vector3d across =
      Normalised(j[kUpperShoulderR] - j[kUpperShoulderL], Eigen::Vector3d::UnitX());
  // One shoulder shrugged, the other not, tilts the line by up to ~20 degrees (UI-PRMD m07);
  // more is the line rolling along the neck.
  const double max_tilt = std::sin(kMaxShoulderTiltDeg * M_PI / 180.0);
  const double tilt = across.dot(axis);
  if (std::abs(tilt) > max_tilt) {
    const Eigen::Vector3d level = Normalised(across - tilt * axis, Eigen::Vector3d::UnitX());
    across = level * std::sqrt(1.0 - max_tilt * max_tilt) + axis * std::copysign(max_tilt, tilt);
  }
  const Eigen::Vector3d back = Normalised(across.cross(axis), Eigen::Vector3d::UnitZ());
  const Eigen::Vector3d top_offset = axis * len.top_offset_m + back * len.top_back_m;
  const Eigen::Vector3d centre =
      0.5 * (0.5 * (j[kUpperShoulderR] + j[kUpperShoulderL]) + (j[kUpperTop] - top_offset));
  j[kUpperShoulderR] = centre + across * len.shoulder_m;
  j[kUpperShoulderL] = centre - across * len.shoulder_m;
  j[kUpperTop] = centre + top_offset;
  j[kUpperBase] = j[kUpperTop] - axis * len.spine_m;
  j[kUpperHead] = AtLength(j[kUpperTop], j[kUpperHead], len.head_m, axis);
  for (const int shoulder : {kUpperShoulderL, kUpperShoulderR}) {
    Eigen::Vector3d& elbow = j[ElbowOf(shoulder)];
    Eigen::Vector3d& wrist = j[WristOf(shoulder)];
    elbow = AtLength(j[shoulder], elbow, len.upper_arm_m, -axis);
    const Eigen::Vector3d upper = Normalised(elbow - j[shoulder], -axis);
    const Eigen::Vector3d forearm = LimitElbow(upper, Normalised(wrist - elbow, upper));
    wrist = elbow + forearm * len.forearm_m;
  }
}

void AdaptUpperBodyLengths(double rate, UpperBodyPose* pose) {
  const auto& j = pose->joints;
  UpperBodyLengths& len = pose->lengths;
  auto blend = [rate](double* length, double measured, double lo, double hi) {
    *length = std::clamp(*length + rate * (measured - *length), lo, hi);
  };
  blend(&len.spine_m, (j[kUpperTop] - j[kUpperBase]).norm(), 0.35, 0.65);
  // The head is the best-seen sphere of the body; its distance follows the fit quickly. The
  // datasets place Head anywhere 6-28 cm above SpineShoulder.
  len.head_m = std::clamp(
      len.head_m + std::max(rate, 0.3) * ((j[kUpperHead] - j[kUpperTop]).norm() - len.head_m), 0.04,
      0.35);
  const Eigen::Vector3d centre = 0.5 * (j[kUpperShoulderR] + j[kUpperShoulderL]);
  const Eigen::Vector3d up = TrunkUp(*pose);
  const Eigen::Vector3d across =
      Normalised(j[kUpperShoulderR] - j[kUpperShoulderL], Eigen::Vector3d::UnitX());
  blend(&len.top_offset_m, (j[kUpperTop] - centre).dot(up), -0.02, 0.10);
  blend(&len.top_back_m, (j[kUpperTop] - centre).dot(Normalised(across.cross(up), up)), -0.04,
        0.08);
  blend(&len.shoulder_m, 0.5 * (j[kUpperShoulderR] - j[kUpperShoulderL]).norm(), 0.12, 0.24);
  // Both arms share their lengths: a foreshortened or occluded arm borrows the other's.
  blend(&len.upper_arm_m,
        0.5 * ((j[kUpperElbowL] - j[kUpperShoulderL]).norm() +
               (j[kUpperElbowR] - j[kUpperShoulderR]).norm()),
        0.18, 0.34);
  blend(&len.forearm_m,
        0.5 * ((j[kUpperWristL] - j[kUpperElbowL]).norm() +
               (j[kUpperWristR] - j[kUpperElbowR]).norm()),
        0.16, 0.32);
}

}  // namespace vt::vision
