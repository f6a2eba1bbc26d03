// A skinned human body (vision/human_body.h) as the renderer draws it: its bind-pose vertices
// with their skin influences and what covers each one (skin, top, trousers, shoes, hair), so one
// mesh takes any outfit's colours. Plain data, no GL: the renderer uploads each mesh once, by its
// id, and skins it in the vertex shader (issue #20).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "base/result.h"
#include "vision/human_body.h"

namespace vt::render {

// What covers a vertex; the index of its colour in an avatar's palette.
enum class AvatarRegion : uint8_t { kSkin, kTop, kTrousers, kShoes, kHair };
inline constexpr int kAvatarRegionCount = 5;

// The most joints a mesh may have: the vertex shader's bone array (3 vec4 a joint, 192 of the
// 256 vertex uniform vectors OpenGL ES 3.0 guarantees). The MakeHuman rig has 53.
inline constexpr int kMaxAvatarJoints = 64;

struct AvatarMesh {
  // Unique among every mesh built in this process, so the renderer's uploaded copy is found
  // again and never confused with another mesh that reused the same address.
  uint64_t id = 0;
  std::string name;  // the body's, for messages
  int joint_count = 0;
  // Per vertex: position x, y, z, normal x, y, z, region (an AvatarRegion as a float).
  std::vector<float> vertices;
  // Per vertex: four joint indices and their four weights (summing to 1).
  std::vector<uint8_t> joints;
  std::vector<float> weights;
  // Three vertex indices per triangle, counter-clockwise seen from outside; the head's first.
  std::vector<uint32_t> triangles;
  // How many triangles, from the first, are the head's (the skull's inside shows through the
  // eye sockets and the mouth, so the renderer draws their back faces too).
  size_t head_triangle_count = 0;

  static constexpr int kFloatsPerVertex = 7;
  size_t vertex_count() const { return vertices.size() / kFloatsPerVertex; }
};

// The region of each vertex of `body`, from the joint that moves it most: pelvis (above the
// hips), spine, clavicles and the upper arms' first half are the top (a short-sleeved shirt or
// a clinic tunic), hips and legs the trousers, feet the shoes, the crown and the back of the head
// hair, the rest (face, neck, forearms, hands) skin.
std::vector<AvatarRegion> AvatarRegions(const vision::HumanBody& body);

// The mesh of `body`, its triangles reordered head first. Fails (naming the body) when the rig has more than kMaxAvatarJoints joints.
Result<AvatarMesh> BuildAvatarMesh(const vision::HumanBody& body);

}  // namespace vt::render
