#include "motion/body_points.h"

#include <string_view>

namespace vt::motion {

Side OppositeSide(Side side) { return side == Side::kLeft ? Side::kRight : Side::kLeft; }
BodyPoint ShoulderOf(Side side) {
  return side == Side::kLeft ? BodyPoint::kShoulderLeft : BodyPoint::kShoulderRight;
}
BodyPoint ElbowOf(Side side) {
  return side == Side::kLeft ? BodyPoint::kElbowLeft : BodyPoint::kElbowRight;
}
BodyPoint WristOf(Side side) {
  return side == Side::kLeft ? BodyPoint::kWristLeft : BodyPoint::kWristRight;
}

bool BodyPoints::HasArm(Side side) const {
  return has(BodyPoint::kShoulderLeft) && has(BodyPoint::kShoulderRight) &&
         has(BodyPoint::kSpineBase) && has(ElbowOf(side)) && has(WristOf(side));
}

std::array<int, kBodyPointCount> BodyPointJoints(const JointRoles& roles) {
  std::array<int, kBodyPointCount> joints{};
  joints[static_cast<int>(BodyPoint::kShoulderLeft)] = roles.joint(JointRole::kShoulderLeft);
  joints[static_cast<int>(BodyPoint::kElbowLeft)] = roles.joint(JointRole::kElbowLeft);
  joints[static_cast<int>(BodyPoint::kWristLeft)] = roles.joint(JointRole::kWristLeft);
  joints[static_cast<int>(BodyPoint::kShoulderRight)] = roles.joint(JointRole::kShoulderRight);
  joints[static_cast<int>(BodyPoint::kElbowRight)] = roles.joint(JointRole::kElbowRight);
  joints[static_cast<int>(BodyPoint::kWristRight)] = roles.joint(JointRole::kWristRight);
  joints[static_cast<int>(BodyPoint::kSpineBase)] = roles.joint(JointRole::kPelvis);
  return joints;
}

BodyPoints BodyPointsFromModel(const std::array<int, kBodyPointCount>& joints,
                               const ModelPose& pose) {
  BodyPoints points;
  for (int p = 0; p < kBodyPointCount; ++p) {
    const int j = joints[p];
    if (j >= 0 && j < static_cast<int>(pose.positions.size())) {
      points.set(static_cast<BodyPoint>(p), pose.positions[j]);
    }
  }
  return points;
}

namespace {
constexpr std::array<std::string_view, kBodyPointCount> kStreamNames = {
    "ShoulderLeft", "ElbowLeft", "WristLeft", "ShoulderRight", "ElbowRight", "WristRight",
    "SpineBase"};
}  // namespace

StreamBodyPoints::StreamBodyPoints(std::span<const std::string> joint_names) {
  columns_.fill(-1);
  for (int c = 0; c < static_cast<int>(joint_names.size()); ++c) {
    for (int p = 0; p < kBodyPointCount; ++p) {
      if (joint_names[c] == kStreamNames[p]) columns_[p] = c;
    }
    if (joint_names[c] == "SpineMid") spine_mid_column_ = c;
  }
}

BodyPoints StreamBodyPoints::Extract(std::span<const Eigen::Vector3d> positions,
                                     std::span<const uint8_t> tracked) const {
  BodyPoints points;
  auto seen = [&](int column) {
    return column >= 0 && column < static_cast<int>(positions.size()) &&
           column < static_cast<int>(tracked.size()) && tracked[column] != 0;
  };
  for (int p = 0; p < kBodyPointCount; ++p) {
    if (seen(columns_[p])) points.set(static_cast<BodyPoint>(p), positions[columns_[p]]);
  }
  if (!points.has(BodyPoint::kSpineBase) && seen(spine_mid_column_)) {
    points.set(BodyPoint::kSpineBase, positions[spine_mid_column_]);
  }
  return points;
}

}  // namespace vt::motion
