// BVH reader (motion/bvh.h) on arbitrary text. Invariants: an error names the file and says why;
// a file that parses is written back by FormatBvh, and that text parses again to the same
// joints (by name and parent), frame count, frame rate and channel values within the writer's
// six decimals.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_support.h"
#include "motion/bvh.h"

namespace {

constexpr char kFile[] = "fuzz.bvh";
// Rotations survive the writer's Euler angles in degrees with 6 decimals far within this, rad.
constexpr double kRotationTolerance = 1e-4;

// Whether `a` and `b` agree within the writer's printed precision (half of its last decimal, in
// metres) plus the rounding of large values' last bits.
bool SameLength(double a, double b, double metres_per_unit) {
  if (!std::isfinite(a) || !std::isfinite(b)) return false;
  return std::abs(a - b) <= 1e-6 * metres_per_unit + 1e-12 * std::abs(a);
}

void CheckRoundTrip(const vt::motion::BvhDocument& doc) {
  const std::string text = vt::motion::FormatBvh(doc);
  vt::motion::BvhReadOptions options;
  options.metres_per_unit = doc.metres_per_unit;
  const auto again = vt::motion::ParseBvh(text, "rewritten.bvh", options);
  VT_FUZZ_CHECK(again.ok(), "the writer's text does not parse: " + again.error().Message());
  const auto& a = doc.skeleton;
  const auto& b = again->skeleton;
  // The writer may add an End Site under a leaf joint, never drop one.
  VT_FUZZ_CHECK(b.joint_count() >= a.joint_count(), "joints lost");
  VT_FUZZ_CHECK(again->clip.frame_count() == doc.clip.frame_count(), "frame count changed");
  VT_FUZZ_CHECK(again->clip.fps() == doc.clip.fps(), "frame rate changed");
  for (int j = 0; j < a.joint_count(); ++j) {
    if (doc.layout[static_cast<size_t>(j)].end_site) continue;  // Their names are made up.
    const int k = b.Find(a.name(j));
    VT_FUZZ_CHECK(k >= 0, "joint '" + a.name(j) + "' lost");
    const std::string parent_a = a.parent(j) < 0 ? "" : a.name(a.parent(j));
    const std::string parent_b = b.parent(k) < 0 ? "" : b.name(b.parent(k));
    VT_FUZZ_CHECK(parent_a == parent_b, "joint '" + a.name(j) + "' changed parent");
    for (int f = 0; f < doc.clip.frame_count(); ++f) {
      const auto& qa = doc.clip.rotation(f, j);
      const auto& qb = again->clip.rotation(f, k);
      VT_FUZZ_CHECK(qa.angularDistance(qb) <= kRotationTolerance,
                    "rotation of '" + a.name(j) + "' frame " + std::to_string(f) + " changed");
      for (int axis = 0; axis < 3; ++axis) {
        VT_FUZZ_CHECK(SameLength(doc.clip.translation(f, j)[axis],
                                 again->clip.translation(f, k)[axis], doc.metres_per_unit),
                      "translation of '" + a.name(j) + "' frame " + std::to_string(f) + " changed");
      }
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto doc = vt::motion::ParseBvh(vt::fuzz::AsText(data, size), kFile);
  if (!doc.ok()) {
    vt::fuzz::CheckError(doc.error(), kFile);
    return 0;
  }
  VT_FUZZ_CHECK(doc->layout.size() == static_cast<size_t>(doc->skeleton.joint_count()),
                "layout and skeleton differ in size");
  VT_FUZZ_CHECK(doc->clip.joint_count() == doc->skeleton.joint_count(),
                "clip and skeleton differ in joints");
  VT_FUZZ_CHECK(doc->metres_per_unit > 0 && std::isfinite(doc->metres_per_unit), "bad unit");
  CheckRoundTrip(*doc);
  return 0;
}
