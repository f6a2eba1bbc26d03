#include "motion/constraint_check.h"

#include <Eigen/Eigenvalues>
#include <cmath>

#include "motion/range_of_motion.h"

namespace vt::motion {

namespace {
// An elbow within this of straight is "straight" to the patient (radians, 20°).
constexpr double kStraightElbowRad = 20.0 * M_PI / 180.0;
}  // namespace

std::optional<ConstraintCheck> MakeConstraintCheck(const Constraint& constraint, bool is_elbow,
                                                   std::span<const ArmPose> arms,
                                                   double arm_length_m) {
  if (arms.empty()) return std::nullopt;
  ConstraintCheck check;
  check.scale_m = arm_length_m;
  const double n = static_cast<double>(arms.size());
  if (is_elbow) {
    if (constraint.type != ConstraintType::kPoint) return std::nullopt;
    check.kind = ConstraintCheckKind::kElbowAngle;
    double angle = 0, forearm = 0;
    for (const ArmPose& arm : arms) {
      angle += ElbowAngle(arm);
      forearm += (arm.wrist - arm.elbow).norm();
    }
    check.elbow_angle_rad = angle / n;
    check.forearm = forearm / n;
    return check;
  }
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const ArmPose& arm : arms) mean += arm.elbow;
  mean /= n;
  check.point = mean;
  if (constraint.type == ConstraintType::kPoint) {
    check.kind = ConstraintCheckKind::kUpperArmPoint;
    return check;
  }
  check.kind = ConstraintCheckKind::kUpperArmPlane;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (const ArmPose& arm : arms) {
    const Eigen::Vector3d d = arm.elbow - mean;
    covariance += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
  check.normal = solver.eigenvectors().col(0).normalized();  // smallest eigenvalue
  // The plane's direction: the in-plane horizontal line, as an arm raised in it points.
  ArmPose in_plane = arms.front();
  Eigen::Vector3d horizontal = check.normal.cross(Eigen::Vector3d::UnitY());
  if (horizontal.norm() < 1e-6) horizontal = Eigen::Vector3d::UnitX();
  horizontal.normalize();
  const double outward = arms.front().side == Side::kLeft ? 1.0 : -1.0;
  if (horizontal.x() * outward < 0 || (horizontal.x() == 0 && horizontal.z() < 0)) {
    horizontal = -horizontal;
  }
  in_plane.elbow = horizontal;
  check.plane_name = ElevationPlaneName(MeasureShoulder(in_plane).plane_deg);
  return check;
}

double ConstraintDeviationM(const ConstraintCheck& check, const ArmPose& arm) {
  switch (check.kind) {
    case ConstraintCheckKind::kElbowAngle: {
      const double delta = std::abs(ElbowAngle(arm) - check.elbow_angle_rad);
      return 2.0 * check.forearm * std::sin(delta / 2.0) * check.scale_m;
    }
    case ConstraintCheckKind::kUpperArmPoint:
      return (arm.elbow - check.point).norm() * check.scale_m;
    case ConstraintCheckKind::kUpperArmPlane:
      return std::abs((arm.elbow - check.point).dot(check.normal)) * check.scale_m;
  }
  return 0;
}

std::string CheckedJointName(const ConstraintCheck& check, Side side) {
  const std::string suffix = side == Side::kLeft ? "Left" : "Right";
  return (check.kind == ConstraintCheckKind::kElbowAngle ? "Elbow" : "Shoulder") + suffix;
}

std::string CheckReferenceName(const ConstraintCheck& check, Side side) {
  if (check.kind == ConstraintCheckKind::kElbowAngle) {
    return side == Side::kLeft ? "ShoulderLeft" : "ShoulderRight";
  }
  return "SpineShoulder";
}

ConstraintType CheckConstraintType(const ConstraintCheck& check) {
  return check.kind == ConstraintCheckKind::kUpperArmPlane ? ConstraintType::kPlane
                                                           : ConstraintType::kPoint;
}

FeedbackPhrase ConstraintReminderPhrase(const ConstraintCheck& check) {
  switch (check.kind) {
    case ConstraintCheckKind::kElbowAngle:
      return M_PI - check.elbow_angle_rad < kStraightElbowRad ? FeedbackPhrase::kKeepElbowStraight
                                                              : FeedbackPhrase::kKeepElbowBent;
    case ConstraintCheckKind::kUpperArmPoint:
      return FeedbackPhrase::kKeepUpperArmStill;
    case ConstraintCheckKind::kUpperArmPlane:
      if (check.plane_name == "abduction") return FeedbackPhrase::kKeepArmToSide;
      if (check.plane_name == "flexion") return FeedbackPhrase::kKeepArmInFront;
      return FeedbackPhrase::kKeepArmInPlane;
  }
  return FeedbackPhrase::kKeepArmInPlane;
}

std::string ConstraintReminder(const ConstraintCheck& check) {
  return std::string(EnglishFeedback(ConstraintReminderPhrase(check)));
}

}  // namespace vt::motion
