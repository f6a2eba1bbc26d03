#include "motion/arm_pose.h"

#include <algorithm>
#include <cmath>

namespace vt::motion {

std::optional<ArmPose> ObserveArm(const BodyPoints& points, Side side, bool mirror,
                                  double arm_length_m) {
  if (!points.HasArm(side) || !(arm_length_m > 0)) return std::nullopt;
  const auto body =
      BodyAxesFromJoints(points.at(BodyPoint::kShoulderLeft), points.at(BodyPoint::kShoulderRight),
                         points.at(BodyPoint::kSpineBase), arm_length_m);
  if (!body) return std::nullopt;
  const Eigen::Vector3d& shoulder = points.at(ShoulderOf(side));
  ArmPose arm;
  arm.body = *body;
  arm.mirrored = mirror;
  arm.side = mirror ? OppositeSide(side) : side;
  arm.elbow = ToBodyRelative(*body, points.at(ElbowOf(side)), shoulder);
  arm.wrist = ToBodyRelative(*body, points.at(WristOf(side)), shoulder);
  if (mirror) {
    arm.elbow = MirrorLeftRight(arm.elbow);
    arm.wrist = MirrorLeftRight(arm.wrist);
  }
  return arm;
}

double ElbowAngle(const ArmPose& arm) {
  const Eigen::Vector3d to_shoulder = -arm.elbow;
  const Eigen::Vector3d to_wrist = arm.wrist - arm.elbow;
  const double n = to_shoulder.norm() * to_wrist.norm();
  if (!(n > 0)) return M_PI;
  return std::acos(std::clamp(to_shoulder.dot(to_wrist) / n, -1.0, 1.0));
}

Eigen::Vector3d ToSensorDirection(const ArmPose& arm, const Eigen::Vector3d& body_direction) {
  const Eigen::Vector3d own = arm.mirrored ? MirrorLeftRight(body_direction) : body_direction;
  return arm.body.axes * own;
}

void ArmLengthEstimator::Add(double time_s, const BodyPoints& points, Side side) {
  if (!points.has(ShoulderOf(side)) || !points.has(ElbowOf(side)) || !points.has(WristOf(side))) {
    return;
  }
  const double length =
      ArmLength(points.at(ShoulderOf(side)), points.at(ElbowOf(side)), points.at(WristOf(side)));
  if (!(length > 0) || !std::isfinite(length)) return;
  if (length_m_ == 0) {
    length_m_ = length;
  } else {
    const double dt = std::max(0.0, time_s - last_time_s_);
    const double alpha = time_constant_s_ > 0 ? 1.0 - std::exp(-dt / time_constant_s_) : 1.0;
    length_m_ += alpha * (length - length_m_);
  }
  last_time_s_ = time_s;
}

}  // namespace vt::motion
