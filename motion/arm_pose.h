// One arm in its owner's body-relative frame (motion/body_relative.h): what the compliance
// metrics compare between the therapist's demonstration and the tracked patient (paper §5), so
// that height, distance to the sensor and stance do not matter.
#pragma once

#include <Eigen/Core>
#include <optional>

#include "motion/body_points.h"
#include "motion/body_relative.h"

namespace vt::motion {

struct ArmPose {
  // The side these coordinates describe: the arm read, or its opposite when read mirrored.
  Side side = Side::kRight;
  // Elbow and wrist relative to the same-side shoulder, in body axes (left, up, forward),
  // divided by the arm length: dimensionless, about [-1, 1] per axis.
  Eigen::Vector3d elbow = Eigen::Vector3d::Zero();
  Eigen::Vector3d wrist = Eigen::Vector3d::Zero();
  // The owner's body axes, to turn a body-relative direction back into the sensor frame.
  BodyAxes body;
  // Read mirrored (left components negated): a body-relative direction must be mirrored again
  // before body.axes turns it into the sensor frame.
  bool mirrored = false;
};

// The arm of `side` in `points`, scaled by `arm_length_m` (> 0). Mirrored (MirrorLeftRight)
// when `mirror`: the result then describes the opposite side, as a mirror image. nullopt when a
// needed point is missing or the body axes are degenerate.
std::optional<ArmPose> ObserveArm(const BodyPoints& points, Side side, bool mirror,
                                  double arm_length_m);

// The elbow's inner angle, radians in [0, pi]: pi when the arm is straight.
double ElbowAngle(const ArmPose& arm);

// A body-relative direction (body axes, mirrored as `arm` was) in the sensor frame of `arm`'s
// owner.
Eigen::Vector3d ToSensorDirection(const ArmPose& arm, const Eigen::Vector3d& body_direction);

// A tracked person's arm length, estimated over time. Kinect changes bone lengths from frame to
// frame (shared/data/README.md), so a single frame's length would make the body-relative
// positions breathe; an exponential mean over about `time_constant_s` steadies them.
class ArmLengthEstimator {
 public:
  explicit ArmLengthEstimator(double time_constant_s = 2.0) : time_constant_s_(time_constant_s) {}
  // Adds the arm of `side` seen at `time_s` (seconds, non-decreasing); ignored when the shoulder,
  // elbow or wrist is missing.
  void Add(double time_s, const BodyPoints& points, Side side);
  // The estimate, metres; 0 before the first usable frame.
  double arm_length_m() const { return length_m_; }

 private:
  double time_constant_s_;
  double length_m_ = 0;
  double last_time_s_ = 0;
};

}  // namespace vt::motion
