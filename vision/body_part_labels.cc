#include "vision/body_part_labels.h"

#include <Eigen/Core>
#include <string_view>

#include "motion/kinect_joints.h"

namespace vt::vision {
namespace {

using Eigen::Vector3d;
namespace kinect = motion::kinect;

// The limb of a rig joint by its name (the MakeHuman game_engine rig, assets/human/README.md):
// bones ending in _l are the body's left.
uint8_t LimbOfRigJoint(std::string_view name) {
  const bool left = name.ends_with("_l");
  const bool right = name.ends_with("_r");
  if (name == "head") return kPartHead;
  if (name.starts_with("neck")) return kPartNeck;
  if (name.starts_with("thigh") || name.starts_with("calf") || name.starts_with("foot") ||
      name.starts_with("ball")) {
    return kPartLegs;
  }
  if (left || right) {
    const int side = left ? 0 : 1;
    if (name.starts_with("upperarm")) return kShoulderPart[side] + 1;  // upper arm
    if (name.starts_with("lowerarm")) return kElbowPart[side] + 1;     // forearm
    if (name.starts_with("clavicle")) return kPartTorsoUpper;
    return kHandPart[side];  // hand, fingers and thumb
  }
  // Root, pelvis, spine_01..03.
  return kPartTorsoLower;
}

bool Near(const std::optional<Vector3d>& joint, const Vector3d& p, double radius) {
  return joint && (*joint - p).squaredNorm() < radius * radius;
}

// The part of a person's pixel at `p` whose rig joint lies in `limb`.
uint8_t PersonPart(uint8_t limb, const Vector3d& p, const KinectFrame& truth) {
  for (int side = 0; side < 2; ++side) {
    const bool arm = limb >= kShoulderPart[side] && limb <= kHandPart[side];
    if (arm && Near(truth[kinect::kWrist[side]], p, kWristPartRadiusM)) return kWristPart[side];
    if (arm && Near(truth[kinect::kElbow[side]], p, kElbowPartRadiusM)) return kElbowPart[side];
  }
  if (limb == kPartHead || limb == kPartNeck || limb == kPartLegs) return limb;
  for (int side = 0; side < 2; ++side) {
    // The shoulder's part takes the trunk's and the upper arm's pixels round the joint; a hand
    // or forearm that passes the shoulder stays itself.
    const bool trunk_or_upper =
        limb == kPartTorsoUpper || limb == kPartTorsoLower || limb == kShoulderPart[side] + 1;
    if (trunk_or_upper && Near(truth[kinect::kShoulder[side]], p, kShoulderPartRadiusM)) {
      return kShoulderPart[side];
    }
  }
  if (limb == kPartTorsoUpper || limb == kPartTorsoLower) {
    // Upper and lower trunk split at SpineMid's height along the spine.
    const auto& base = truth[kinect::kSpineBase];
    const auto& mid = truth[kinect::kSpineMid];
    const auto& top = truth[kinect::kSpineShoulder];
    if (base && mid && top) {
      const Vector3d axis = *top - *base;
      return axis.dot(p - *mid) >= 0.0 ? kPartTorsoUpper : kPartTorsoLower;
    }
    return limb;
  }
  return limb;
}

}  // namespace

std::vector<uint8_t> RigLimbParts(const HumanBody& body) {
  std::vector<uint8_t> out;
  out.reserve(body.joints.size());
  for (const BodyJoint& joint : body.joints) out.push_back(LimbOfRigJoint(joint.name));
  return out;
}

std::vector<uint8_t> BodyPartLabels(const IdealDepth& ideal, const std::vector<uint8_t>& rig_limbs,
                                    const KinectFrame& truth) {
  std::vector<uint8_t> labels(ideal.label.size(), kPartBackground);
  for (int v = 0; v < ideal.height(); ++v) {
    for (int u = 0; u < ideal.width(); ++u) {
      const size_t i = ideal.index(u, v);
      switch (ideal.label[i]) {
        case SurfaceLabel::kBystander:
          labels[i] = kPartOtherPerson;
          break;
        case SurfaceLabel::kFurniture:
          labels[i] = kPartFurniture;
          break;
        case SurfaceLabel::kPerson: {
          const uint8_t rig = ideal.part[i];
          // A person's pixel without a part (none should exist) counts as trunk.
          const uint8_t limb = rig < rig_limbs.size() ? rig_limbs[rig] : uint8_t{kPartTorsoLower};
          const Vector3d p = ideal.intrinsics.Unproject(u, v, ideal.z_m[i]);
          labels[i] = PersonPart(limb, p, truth);
          break;
        }
        default:
          break;
      }
    }
  }
  return labels;
}

}  // namespace vt::vision
