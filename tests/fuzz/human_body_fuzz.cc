// The glTF body reader (vision/human_body.h) on arbitrary .glb bytes. Invariants: a refusal names
// the file; an accepted body is one the skinning can use safely: parents before children, every
// influence's joint in the rig and its weights summing to 1, every triangle's vertices in the
// mesh, as many normals as positions.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "fuzz_support.h"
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
  return 0;
}
