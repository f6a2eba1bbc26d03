// An exercise's detected constraints (paper §3.1), checked on a tracked patient (§5: "constraint
// violation feedback"). The demonstration's constraints are about joint rotations, which a depth
// sensor does not measure; a check restates each one in what positions show:
// - the elbow's point constraint (the wrist fixed in the upper arm's frame) is an elbow angle
//   kept: the deviation is the chord the wrist moves through, at the forearm's length;
// - the shoulder's point or plane constraint (the elbow's path in the collar's frame) is the
//   elbow's path in the body-relative frame: the distance from the demonstrated point or plane.
// The elbow's plane constraint is a hinge moving in its own plane, which every elbow does; the
// plane's orientation in the upper arm's frame needs the upper arm's twist, which positions do
// not give, so it is not checked.
#pragma once

#include <Eigen/Core>
#include <span>
#include <string>
#include <string_view>

#include "motion/arm_pose.h"
#include "motion/constraints.h"
#include "motion/feedback_phrase.h"

namespace vt::motion {

enum class ConstraintCheckKind {
  kElbowAngle,     // the elbow keeps one angle (elbow point constraint)
  kUpperArmPoint,  // the upper arm stays put (shoulder point constraint)
  kUpperArmPlane,  // the upper arm moves in one plane (shoulder plane constraint)
};

struct ConstraintCheck {
  ConstraintCheckKind kind = ConstraintCheckKind::kElbowAngle;
  // The demonstration's elbow angle, radians (kElbowAngle).
  double elbow_angle_rad = M_PI;
  // Forearm length in arm lengths (kElbowAngle).
  double forearm = 0.5;
  // Body-relative elbow point (kUpperArmPoint) or a point on the plane (kUpperArmPlane), arm
  // lengths; the plane's unit normal in body axes.
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitX();
  // The plane's clinical name when kUpperArmPlane ("abduction", "flexion"...: ElevationPlaneName
  // of the plane's direction), for the reminder.
  std::string_view plane_name;
  // The demonstration's arm length, metres: deviations are reported at the demonstration's scale.
  double scale_m = 1.0;
};

// The check of a constraint from the demonstration's arm over the constraint's frames
// (`arms`, one per frame of [first, last]; non-empty). `is_elbow` says whether `constraint` is
// on the elbow (else the shoulder). nullopt for the elbow's plane constraint (not checkable).
std::optional<ConstraintCheck> MakeConstraintCheck(const Constraint& constraint, bool is_elbow,
                                                   std::span<const ArmPose> arms,
                                                   double arm_length_m);

// How far `arm` (body-relative, on the check's side) is from satisfying the check, metres >= 0.
double ConstraintDeviationM(const ConstraintCheck& check, const ArmPose& arm);

// The joint checked ("Elbow" or "Shoulder") and its reference ("Shoulder" or "SpineShoulder"),
// as Kinect v2 names on `side`, e.g. "ElbowRight".
std::string CheckedJointName(const ConstraintCheck& check, Side side);
std::string CheckReferenceName(const ConstraintCheck& check, Side side);
ConstraintType CheckConstraintType(const ConstraintCheck& check);

// What the patient is told when the check is violated: the phrase, and its English text
// ("Keep your elbow straight").
FeedbackPhrase ConstraintReminderPhrase(const ConstraintCheck& check);
std::string ConstraintReminder(const ConstraintCheck& check);

}  // namespace vt::motion
