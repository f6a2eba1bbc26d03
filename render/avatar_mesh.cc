// Avatar meshes from skinned bodies (avatar_mesh.h).
#include "render/avatar_mesh.h"

#include <algorithm>
#include <atomic>
#include <limits>
#include <string_view>

#include "vision/body_variation.h"
#include "vision/triangle_mesh.h"

namespace vt::render {
namespace {

// Where the hair is on a head: its highest part, and its back down to the nape. Heights are
// fractions of the head from the head bone's root (the skull's base) to its crown.
constexpr double kHairFromCrown = 0.40;  // the top 40 % of the head all round
constexpr double kHairBackFrom = 0.15;   // behind the ears from 15 % of its height up
constexpr double kHairBehindM = 0.015;   // "behind": this far behind the head bone's root
// The upper arm is covered to this fraction of its length (a short sleeve).
constexpr double kSleeveEnd = 0.5;

// The regions, from each vertex's dominant joint (vision::DominantJoints).
std::vector<AvatarRegion> RegionsOf(const vision::HumanBody& body,
                                    const std::vector<uint8_t>& dominant) {
  const int head_joint = body.JointIndex("head");
  double head_base = 0.0, crown = 0.0, head_z = 0.0;
  if (head_joint >= 0) {
    const vision::BodyJoint& head = body.joints[static_cast<size_t>(head_joint)];
    head_base = head.head.y();
    head_z = head.head.z();
    crown = head_base;
    for (size_t v = 0; v < body.positions.size(); ++v) {
      if (dominant[v] == head_joint) crown = std::max(crown, double{body.positions[v].y()});
    }
  }
  const int pelvis = body.JointIndex("pelvis");
  const double waist = pelvis >= 0 ? body.joints[static_cast<size_t>(pelvis)].head.y() : -1.0;

  std::vector<AvatarRegion> regions(body.positions.size(), AvatarRegion::kSkin);
  for (size_t v = 0; v < body.positions.size(); ++v) {
    if (dominant[v] == vision::kNoBodyPart || dominant[v] >= body.joints.size()) continue;
    const vision::BodyJoint& joint = body.joints[dominant[v]];
    const std::string_view name = joint.name;
    const Eigen::Vector3d p = body.positions[v].cast<double>();
    AvatarRegion& region = regions[v];
    if (name == "head") {
      const double height = crown > head_base ? (p.y() - head_base) / (crown - head_base) : 0.0;
      const bool top = height > 1.0 - kHairFromCrown;
      const bool back = height > kHairBackFrom && p.z() < head_z - kHairBehindM;
      if (top || back) region = AvatarRegion::kHair;
    } else if (name == "pelvis") {
      region = p.y() > waist ? AvatarRegion::kTop : AvatarRegion::kTrousers;
    } else if (name.starts_with("spine") || name.starts_with("clavicle")) {
      region = AvatarRegion::kTop;
    } else if (name.starts_with("upperarm")) {
      if (vision::AlongBone(joint, p) < kSleeveEnd) region = AvatarRegion::kTop;
    } else if (name.starts_with("thigh") || name.starts_with("calf")) {
      region = AvatarRegion::kTrousers;
    } else if (name.starts_with("foot") || name.starts_with("ball")) {
      region = AvatarRegion::kShoes;
    }
  }
  return regions;
}

}  // namespace

std::vector<AvatarRegion> AvatarRegions(const vision::HumanBody& body) {
  return RegionsOf(body, vision::DominantJoints(body));
}

Result<AvatarMesh> BuildAvatarMesh(const vision::HumanBody& body) {
  if (body.joints.size() > static_cast<size_t>(kMaxAvatarJoints)) {
    return Error{body.name, 0,
                 "the body's rig has " + std::to_string(body.joints.size()) +
                     " joints; an avatar may have at most " + std::to_string(kMaxAvatarJoints)};
  }
  static std::atomic<uint64_t> next_id{1};
  AvatarMesh mesh;
  mesh.id = next_id++;
  mesh.name = body.name;
  mesh.joint_count = static_cast<int>(body.joints.size());
  const std::vector<uint8_t> dominant = vision::DominantJoints(body);
  const std::vector<AvatarRegion> regions = RegionsOf(body, dominant);
  const size_t n = body.positions.size();
  mesh.vertices.reserve(n * AvatarMesh::kFloatsPerVertex);
  mesh.joints.reserve(n * 4);
  mesh.weights.reserve(n * 4);
  for (size_t v = 0; v < n; ++v) {
    const Eigen::Vector3f& p = body.positions[v];
    const Eigen::Vector3f normal =
        v < body.normals.size() ? body.normals[v] : Eigen::Vector3f::UnitY();
    mesh.vertices.insert(mesh.vertices.end(), {p.x(), p.y(), p.z(), normal.x(), normal.y(),
                                               normal.z(), static_cast<float>(regions[v])});
    for (int k = 0; k < 4; ++k) {
      const uint8_t joint = body.influence_joints[v][static_cast<size_t>(k)];
      const float weight = body.influence_weights[v][k];
      // An influence on a joint the rig lacks weighs nothing (the loader checks; this keeps the
      // shader's array index in range whatever a file says).
      const bool valid = joint < body.joints.size();
      mesh.joints.push_back(valid ? joint : 0);
      mesh.weights.push_back(valid ? weight : 0.0f);
    }
  }
  // The head's triangles first: those with a vertex the head moves most.
  const int head = body.JointIndex("head");
  auto on_head = [&](size_t t) {
    for (size_t k = 0; k < 3; ++k) {
      const uint32_t v = body.triangles[3 * t + k];
      if (head >= 0 && v < dominant.size() && dominant[v] == head) return true;
    }
    return false;
  };
  mesh.triangles.reserve(body.triangles.size());
  for (const bool head_pass : {true, false}) {
    for (size_t t = 0; t < body.triangle_count(); ++t) {
      if (on_head(t) != head_pass) continue;
      mesh.triangles.insert(mesh.triangles.end(), body.triangles.begin() + 3 * t,
                            body.triangles.begin() + 3 * t + 3);
    }
    if (head_pass) mesh.head_triangle_count = mesh.triangles.size() / 3;
  }
  return mesh;
}

}  // namespace vt::render
