#include "render/figure_builder.h"

#include <algorithm>
#include <cstddef>
#include <optional>
#include <vector>

#include "motion/kinect_joints.h"

namespace vt::render {
namespace {

using motion::JointRole;

// A joint without a role and its own parent neither: a limb-sized sphere.
constexpr double kDefaultJointRadiusM = 0.045;
// An unnamed leaf (head top, finger tip) tapers to this fraction of its parent's radius.
constexpr double kLeafRadiusFraction = 0.6;
// Rest offsets shorter than this are zero-length bones (metres).
constexpr double kZeroLengthM = 1e-6;

// The role played by a Kinect v2 joint name, if any.
std::optional<JointRole> RoleOfKinectName(std::string_view name) {
  for (int r = 0; r < motion::kJointRoleCount; ++r) {
    const auto role = static_cast<JointRole>(r);
    const auto kinect = motion::KinectNameForRole(role);
    if (kinect && *kinect == name) return role;
  }
  return std::nullopt;
}

}  // namespace

double JointRadiusForRole(JointRole role) {
  switch (role) {
    case JointRole::kPelvis:
      return 0.11;
    case JointRole::kSpine:
      return 0.11;
    case JointRole::kChest:
      return 0.12;
    case JointRole::kNeck:
      return 0.05;
    case JointRole::kHead:
      return 0.10;
    case JointRole::kClavicleLeft:
    case JointRole::kClavicleRight:
    case JointRole::kShoulderLeft:
    case JointRole::kShoulderRight:
      return 0.05;
    case JointRole::kElbowLeft:
    case JointRole::kElbowRight:
      return 0.045;
    case JointRole::kWristLeft:
    case JointRole::kWristRight:
      return 0.04;
    case JointRole::kHandLeft:
    case JointRole::kHandRight:
      return 0.035;
    case JointRole::kHandTipLeft:
    case JointRole::kHandTipRight:
      return 0.025;
    case JointRole::kThumbLeft:
    case JointRole::kThumbRight:
      return 0.02;
    case JointRole::kHipLeft:
    case JointRole::kHipRight:
      return 0.07;
    case JointRole::kKneeLeft:
    case JointRole::kKneeRight:
      return 0.055;
    case JointRole::kAnkleLeft:
    case JointRole::kAnkleRight:
      return 0.045;
    case JointRole::kFootLeft:
    case JointRole::kFootRight:
      return 0.04;
    case JointRole::kCount:
      break;
  }
  return kDefaultJointRadiusM;
}

FigureDrawable BuildFigure(const motion::Skeleton& skeleton, const motion::JointRoles& roles,
                           const motion::ModelPose& pose, Rgba colour,
                           const FigureOptions& options) {
  const int joint_count = skeleton.joint_count();
  FigureDrawable figure;
  figure.colour = colour;

  // Radii by role, in skeleton order; a joint without a role inherits along the tree (parents
  // come first in the depth-first order).
  std::vector<double> radius(static_cast<size_t>(joint_count), kDefaultJointRadiusM);
  std::vector<int> child_count(static_cast<size_t>(joint_count), 0);
  for (int j = 0; j < joint_count; ++j) {
    if (skeleton.parent(j) != motion::Skeleton::kNoParent) ++child_count[skeleton.parent(j)];
  }
  for (int j = 0; j < joint_count; ++j) {
    const int parent = skeleton.parent(j);
    if (const auto role = roles.RoleOf(j)) {
      radius[j] = JointRadiusForRole(*role);
    } else if (parent != motion::Skeleton::kNoParent) {
      radius[j] = radius[parent] * (child_count[j] == 0 ? kLeafRadiusFraction : 1.0);
    }
  }

  // figure_index[j]: joint j's index in the figure, or, for a joint left out, the figure index
  // of the nearest kept ancestor (-1 if none).
  std::vector<int> figure_index(static_cast<size_t>(joint_count), -1);
  for (int j = 0; j < joint_count && j < static_cast<int>(pose.positions.size()); ++j) {
    const int parent = skeleton.parent(j);
    const int attach = parent == motion::Skeleton::kNoParent ? -1 : figure_index[parent];
    const double rest_length = skeleton.rest_offset(j).norm();
    const bool zero_length = parent != motion::Skeleton::kNoParent && rest_length < kZeroLengthM;
    const bool short_leaf = parent != motion::Skeleton::kNoParent && child_count[j] == 0 &&
                            rest_length < options.min_leaf_bone_m;
    if (zero_length || short_leaf) {
      figure_index[j] = attach;
      continue;
    }
    const int index = static_cast<int>(figure.joints.size());
    figure_index[j] = index;
    figure.joints.push_back(pose.positions[j]);
    figure.joint_radius_m.push_back(radius[j] * options.radius_scale);
    if (attach >= 0 && (pose.positions[j] - figure.joints[attach]).norm() >= kZeroLengthM) {
      figure.bones.emplace_back(attach, index);
    }
  }

  int pelvis = roles.joint(JointRole::kPelvis);
  if (pelvis < 0 && joint_count > 0) pelvis = 0;  // the root stands in for it
  if (pelvis >= 0 && pelvis < static_cast<int>(figure_index.size())) {
    figure.pelvis = figure_index[pelvis];
  }
  return figure;
}

FigureDrawable BuildFigure(const motion::Skeleton& skeleton, const motion::ModelPose& pose,
                           Rgba colour, const FigureOptions& options) {
  auto roles = motion::ResolveJointRoles(skeleton);
  return BuildFigure(skeleton, roles.ok() ? roles.value() : motion::JointRoles(), pose, colour,
                     options);
}

FigureDrawable BuildFigureFromStream(std::span<const std::string> joint_names,
                                     std::span<const Eigen::Vector3d> positions,
                                     std::span<const uint8_t> tracked, Rgba colour,
                                     const FigureOptions& options) {
  FigureDrawable figure;
  figure.colour = colour;
  const size_t count = std::min({joint_names.size(), positions.size(), tracked.size()});

  // Figure index of each column, -1 where untracked.
  std::vector<int> figure_index(count, -1);
  for (size_t column = 0; column < count; ++column) {
    if (tracked[column] == 0) continue;
    figure_index[column] = static_cast<int>(figure.joints.size());
    figure.joints.push_back(positions[column]);
    const auto role = RoleOfKinectName(joint_names[column]);
    figure.joint_radius_m.push_back((role ? JointRadiusForRole(*role) : kDefaultJointRadiusM) *
                                    options.radius_scale);
    if (role == JointRole::kPelvis) figure.pelvis = figure_index[column];
  }
  for (size_t column = 0; column < count; ++column) {
    if (figure_index[column] < 0) continue;
    const std::string_view parent_name = motion::KinectJointParent(joint_names[column]);
    if (parent_name.empty()) continue;
    const auto parent = std::find(joint_names.begin(), joint_names.begin() + count, parent_name);
    if (parent == joint_names.begin() + count) continue;
    const int parent_index = figure_index[static_cast<size_t>(parent - joint_names.begin())];
    if (parent_index < 0) continue;  // the bone's other end is not tracked
    figure.bones.emplace_back(parent_index, figure_index[column]);
  }
  return figure;
}

FigureDrawable BuildFigureFromStream(const motion::SkeletonStream& stream, int frame, Rgba colour,
                                     const FigureOptions& options) {
  const size_t joint_count = static_cast<size_t>(stream.joint_count());
  const size_t first = static_cast<size_t>(frame) * joint_count;
  return BuildFigureFromStream(
      stream.joint_names,
      std::span<const Eigen::Vector3d>(stream.positions).subspan(first, joint_count),
      std::span<const uint8_t>(stream.tracked).subspan(first, joint_count), colour, options);
}

}  // namespace vt::render
