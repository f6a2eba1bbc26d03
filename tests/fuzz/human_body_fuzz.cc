// The glTF body reader (vision/human_body.h) on arbitrary .glb bytes. Invariants: a refusal names
// the file; an accepted body is one the skinning can use safely: parents before children, every
// influence's joint in the rig and its weights summing to 1, every triangle's vertices in the
// mesh, as many normals as positions; and posing it (the poser, the skinning and the pinning the
// avatars and the depth world run on every accepted body) gives finite transforms.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "fuzz_support.h"
#include "vision/body_pin.h"
#include "vision/body_pose.h"
#include "vision/human_body.h"

namespace {

constexpr char kFile[] = "fuzz.glb";

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto body = vt::vision::ParseHumanBodyGlb(std::span<const uint8_t>(data, size), kFile);
  if (!body.ok()) {
    vt::fuzz::CheckError(body.error(), kFile);
    return 0;
  }
  const size_t joints = body->joints.size();
  VT_FUZZ_CHECK(joints >= 1 && joints <= 256, "joint count");
  for (size_t j = 0; j < joints; ++j) {
    VT_FUZZ_CHECK(body->joints[j].parent < static_cast<int>(j), "a parent after its child");
  }
  const size_t vertices = body->positions.size();
  VT_FUZZ_CHECK(body->normals.size() == vertices, "normals");
  VT_FUZZ_CHECK(body->influence_joints.size() == vertices, "influence joints");
  VT_FUZZ_CHECK(body->influence_weights.size() == vertices, "influence weights");
  for (size_t v = 0; v < vertices; ++v) {
    double sum = 0;
    for (int k = 0; k < 4; ++k) {
      const float weight = body->influence_weights[v][k];
      VT_FUZZ_CHECK(weight >= 0, "a negative weight");
      if (weight > 0) {
        VT_FUZZ_CHECK(body->influence_joints[v][static_cast<size_t>(k)] < joints, "joint index");
      }
      sum += weight;
    }
    VT_FUZZ_CHECK(std::abs(sum - 1.0) <= 1e-3, "weights do not sum to 1");
  }
  VT_FUZZ_CHECK(body->triangles.size() % 3 == 0, "partial triangle");
  for (const uint32_t index : body->triangles) VT_FUZZ_CHECK(index < vertices, "triangle index");

  // A frame of its own bind points moved a little: every bone is aimed, every limb pinned.
  vt::vision::KinectFrame frame;
  for (int k = 0; k < 25; ++k) {
    frame[static_cast<size_t>(k)] =
        vt::vision::KinectBindPoint(*body, k) + Eigen::Vector3d(0.01 * (k % 3), 0.02, -0.01);
  }
  vt::vision::BodyPoser poser(*body);
  const vt::vision::BodyPose pose = poser.Pose(frame);
  auto skinning =
      vt::vision::SkinningTransforms(*body, pose.local_rotations, pose.root_translation);
  vt::vision::PinToJoints(*body, frame, &skinning);
  VT_FUZZ_CHECK(skinning.size() == joints, "one transform per joint");
  // A rig of sane size (every point within a kilometre) may aim bones anywhere, but never at NaN.
  bool sane = true;
  for (const auto& joint : body->joints) {
    sane = sane && joint.head.allFinite() && joint.tail.allFinite() &&
           joint.head.cwiseAbs().maxCoeff() < 1e3 && joint.tail.cwiseAbs().maxCoeff() < 1e3;
  }
  for (const auto& [name, point] : body->kinect_bind_positions) {
    sane = sane && point.allFinite() && point.cwiseAbs().maxCoeff() < 1e3;
  }
  for (const auto& m : skinning) {
    VT_FUZZ_CHECK(!sane || m.matrix().allFinite(), "non-finite skinning");
  }
  return 0;
}
