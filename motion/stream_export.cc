#include "motion/stream_export.h"

#include <algorithm>
#include <cmath>

#include "motion/forward_kinematics.h"
#include "motion/kinect_joints.h"

namespace vt::motion {
using Eigen::Vector3d;

SensorPlacement PlaceInFrontOfSensor(std::span<const Vector3d> frame0, const JointRoles& roles,
                                     const StreamExportOptions& options) {
  SensorPlacement placement;
  const int pelvis = roles.joint(JointRole::kPelvis);
  const int left = roles.joint(JointRole::kShoulderLeft),
            right = roles.joint(JointRole::kShoulderRight);
  if (pelvis < 0 || left < 0 || right < 0) return placement;
  const Vector3d lateral = frame0[left] - frame0[right];  // toward the person's left
  Vector3d forward = lateral.cross(Vector3d::UnitY());
  forward.y() = 0;
  if (forward.norm() < 1e-9) return placement;
  forward.normalize();
  if (forward.z() < -0.9 && frame0[pelvis].z() >= 0.5) return placement;  // already placed
  // Turn about the vertical so `forward` becomes -z (toward the sensor).
  const double angle = std::atan2(forward.x(), forward.z()) - std::atan2(0.0, -1.0);
  placement.rotation = Eigen::AngleAxisd(-angle, Vector3d::UnitY()).toRotationMatrix();
  placement.pivot = frame0[pelvis];
  placement.target = Vector3d(0, 0, options.sensor_distance_m);
  return placement;
}

SkeletonStream ExportSkeletonStream(const Skeleton& skeleton, const Clip& clip,
                                    const JointRoles& roles, const StreamExportOptions& options) {
  // Kinect joints in JointType order, with the skeleton joint playing each.
  std::vector<std::pair<std::string_view, int>> columns;
  for (std::string_view kinect : kKinectJointNames) {
    for (int r = 0; r < kJointRoleCount; ++r) {
      const auto role = static_cast<JointRole>(r);
      if (KinectNameForRole(role) == kinect && roles.has(role)) {
        columns.emplace_back(kinect, roles.joint(role));
      }
    }
  }
  SkeletonStream stream;
  for (const auto& [name, joint] : columns) stream.joint_names.emplace_back(name);
  stream.metadata = {
      {"units", "m"},
      {"frame", "camera (x: sensor's left, y: up, z: from sensor toward the person)"},
      {"fps", std::to_string(static_cast<int>(std::lround(clip.fps())))}};
  const auto model = ClipModelPositions(skeleton, clip);
  const int n = skeleton.joint_count();
  if (clip.frame_count() == 0) return stream;
  const SensorPlacement placement = PlaceInFrontOfSensor(
      std::span<const Vector3d>(model.data(), static_cast<size_t>(n)), roles, options);
  std::vector<Vector3d> positions(columns.size());
  const std::vector<uint8_t> tracked(columns.size(), 1);
  for (int f = 0; f < clip.frame_count(); ++f) {
    for (size_t c = 0; c < columns.size(); ++c) {
      positions[c] = placement.Apply(model[static_cast<size_t>(f) * n + columns[c].second]);
    }
    stream.AppendFrame(f / clip.fps(), positions, tracked);
  }
  return stream;
}

}  // namespace vt::motion
