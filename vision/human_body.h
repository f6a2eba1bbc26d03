// A skinned human body (glTF 2.0, the CC0 MakeHuman bodies of ../shared/assets/human): its mesh
// in the bind pose, its rig, and where the Kinect v2 joints sit on it; posed by linear blend
// skinning. The one body module of the depth world (synthetic depth of people, issue #18) and of
// the on-screen avatars (issue #20). Pure C++ and Eigen; the file is read with tinygltf; no GL.
//
// The files' conventions (assets/human/README.md): metres, +Y up, the body faces +Z with its left
// at +X, feet on y = 0; in the bind pose every joint has identity rotation, so a joint's bind
// transform is a translation to its head.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "base/result.h"

namespace vt::vision {

// One bone of the rig.
struct BodyJoint {
  std::string name;  // e.g. "upperarm_r"
  int parent = -1;   // index into HumanBody::joints; -1 for the root
  // Bind-pose world positions of the bone's two ends, metres.
  Eigen::Vector3d head = Eigen::Vector3d::Zero();
  Eigen::Vector3d tail = Eigen::Vector3d::Zero();
};

struct HumanBody {
  std::string name;  // the mesh node's name, e.g. "male_average"
  // Parents before children (the files list them so, and the loader checks it).
  std::vector<BodyJoint> joints;
  // The body's skin (the eyes are left out), bind pose, metres.
  std::vector<Eigen::Vector3f> positions;
  std::vector<Eigen::Vector3f> normals;
  // Up to four influences per vertex: joint indices and weights summing to 1.
  std::vector<std::array<uint8_t, 4>> influence_joints;
  std::vector<Eigen::Vector4f> influence_weights;
  // Three vertex indices per triangle.
  std::vector<uint32_t> triangles;
  // The 25 Kinect v2 joints in the bind pose, by Kinect name ("SpineBase", "HandRight", ...).
  std::map<std::string, Eigen::Vector3d> kinect_bind_positions;

  // The joint called `name`, or -1.
  int JointIndex(const std::string& name) const;
  size_t triangle_count() const { return triangles.size() / 3; }
};

// Reads the .glb (or .gltf) at `path`: its first skinned mesh's first primitive (the body), its
// skin and the scene's Kinect v2 bind positions. Errors name the file and say what is missing or
// malformed: not glTF, no skin, an attribute of the wrong type or count, an index out of range,
// weights that do not sum to 1, a joint listed before its parent.
Result<HumanBody> LoadHumanBody(const std::string& path);

// The same from the bytes of a .glb file; `name` stands for the file in errors.
Result<HumanBody> ParseHumanBodyGlb(std::span<const uint8_t> bytes, const std::string& name);

// The skinning transform of every joint (posed world transform times the inverse bind
// transform) from each joint's rotation relative to its bind orientation, in its parent's frame
// (`local_rotations`, one per joint; identity everywhere is the bind pose), with the root moved
// by `root_translation`.
std::vector<Eigen::Affine3f> SkinningTransforms(const HumanBody& body,
                                                std::span<const Eigen::Quaternionf> local_rotations,
                                                const Eigen::Vector3f& root_translation);

// The skin's vertices under `skinning` (one transform per joint, SkinningTransforms): each
// vertex is the weighted sum of its influences' transforms applied to it (linear blend
// skinning). `out` is resized to the vertex count.
void SkinVertices(const HumanBody& body, std::span<const Eigen::Affine3f> skinning,
                  std::vector<Eigen::Vector3f>* out);
// The same for vertex `v` alone (a few points of the skin, where skinning all would be waste).
Eigen::Vector3f SkinVertex(const HumanBody& body, std::span<const Eigen::Affine3f> skinning,
                           size_t v);

// Where `point` lies along `joint`'s bone in the bind pose: 0 at its head, 1 at its tail,
// clamped to [0, 1] (0 for a bone of no length).
double AlongBone(const BodyJoint& joint, const Eigen::Vector3d& point);

}  // namespace vt::vision
