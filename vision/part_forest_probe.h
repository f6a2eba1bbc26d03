// The depth-comparison feature of the part forest (vision/part_forest.h; CVPR 2011 Eq. 1), as both
// inference (part_forest.cc) and training (part_forest_training.cc) evaluate it: one definition,
// so the responses training chose its thresholds on are the ones inference compares with them.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "vision/depth_image.h"
#include "vision/part_forest.h"

namespace vt::vision::part_forest_internal {

// The depth a probe reads for a reading: holes (0) and readings beyond the background constant
// read as the constant (CVPR 2011 section 3.2), so responses lie in +-kPartBackgroundDepthMm.
inline int ProbeDepth(uint16_t mm) {
  // 0 wraps to 65535 and is clamped with the far readings.
  return std::min(static_cast<int>(static_cast<uint16_t>(mm - 1)), kPartBackgroundDepthMm - 1) + 1;
}

// An image as probes read it; does not own the pixels.
struct ProbeImage {
  const uint16_t* depth_mm = nullptr;
  int width = 0;
  int height = 0;
  // Focal lengths in pixels, times 1000: a probe offset of o metres at 1 m is o * focal / depth_mm
  // pixels at a pixel of depth_mm millimetres.
  float focal_x_mm = 0.0f;
  float focal_y_mm = 0.0f;

  static ProbeImage Of(const DepthImage& image) {
    const DepthIntrinsics& in = image.intrinsics;
    return {image.depth_mm.data(), in.width, in.height,
            static_cast<float>(in.width / in.XzFactor() * 1000.0),
            static_cast<float>(in.height / in.YzFactor() * 1000.0)};
  }
};

// The most pixels per metre-at-1-m a probe is scaled by (a pixel 1 mm from a 100,000-pixel focal
// length): with offsets within +-kPartMaxOffsetM it keeps every probe coordinate inside int range.
inline constexpr float kMaxProbeScale = 1e8f;

// Four lanes (GCC and Clang vector extensions: SSE2 on x86-64, NEON on ARM, plain code elsewhere),
// so that both probes' coordinates come from one multiply and one add.
using V4f = float __attribute__((vector_size(16)));
using V4i = int32_t __attribute__((vector_size(16)));
using V4u = uint32_t __attribute__((vector_size(16)));

// The pixel a feature is evaluated at, as Response takes it: base (x, y, x, y), the pixel's
// coordinates shifted by 1.5 (see Response), and scale (sx, sy, sx, sy), the pixels per
// metre-at-1-m at its depth.
struct ProbeOrigin {
  V4f base;
  V4f scale;

  float scale_x() const { return scale[0]; }
  float scale_y() const { return scale[1]; }

  static ProbeOrigin Of(int u, int v, float scale_x, float scale_y) {
    const float x = static_cast<float>(u) + 1.5f;
    const float y = static_cast<float>(v) + 1.5f;
    return {V4f{x, y, x, y}, V4f{scale_x, scale_y, scale_x, scale_y}};
  }
  // (u, v) must lie in the image.
  static ProbeOrigin At(const ProbeImage& image, int u, int v) {
    const float per_mm =
        1.0f / static_cast<float>(ProbeDepth(
                   image.depth_mm[static_cast<size_t>(v) * static_cast<size_t>(image.width) +
                                  static_cast<size_t>(u)]));
    return Of(u, v, Bounded(image.focal_x_mm * per_mm), Bounded(image.focal_y_mm * per_mm));
  }

 private:
  // A scale from a degenerate field of view (infinite, NaN) is clamped too.
  static float Bounded(float scale) {
    return std::fabs(scale) <= kMaxProbeScale ? scale : kMaxProbeScale;
  }
};

// f(I, x) = d(x + u / d(x)) - d(x + v / d(x)), millimetres (CVPR 2011 Eq. 1), for `offsets`
// (u_x, u_y, v_x, v_y), metres at 1 m within +-kPartMaxOffsetM, each rounded to the nearest
// pixel. A probe off the image reads kPartBackgroundDepthMm, as ProbeDepth reads a hole.
inline int Response(const ProbeImage& image, const ProbeOrigin& at, const float* offsets) {
  V4f offset;
  std::memcpy(&offset, offsets, sizeof offset);
  // |offset * scale| <= 1e9, so the conversion is defined. The 1.5 in the origin is the
  // rounding's 0.5 and a shift by one pixel: truncation then floors everything from one pixel
  // left of (or above) the image on, and whatever lies further out is below 0 after the - 1 too.
  const V4i g = __builtin_convertvector(at.base + offset * at.scale, V4i) - 1;
  const V4u size = {static_cast<uint32_t>(image.width), static_cast<uint32_t>(image.height),
                    static_cast<uint32_t>(image.width), static_cast<uint32_t>(image.height)};
  // Unsigned: below 0 wraps past the size, and the products below wrap instead of overflowing.
  const V4u pixel = __builtin_convertvector(g, V4u);
  const V4i inside_axis = pixel < size;
  // Lanes 0 and 2: whether probe u, v is inside, and its pixel index (exact inside the image:
  // width and height are at most 65535, see Readable in part_forest.cc).
  const V4i inside = inside_axis & __builtin_shufflevector(inside_axis, inside_axis, 1, 0, 3, 2);
  const V4u terms = pixel * V4u{1, size[0], 1, size[0]};
  const V4u index = terms + __builtin_shufflevector(terms, terms, 1, 0, 3, 2);
  // Selects, not branches: whether a probe leaves the image depends on the pixel, and a
  // mispredicted branch costs more than the load of pixel 0 it is replaced by.
  const int read_u = ProbeDepth(image.depth_mm[inside[0] != 0 ? index[0] : 0]);
  const int read_v = ProbeDepth(image.depth_mm[inside[2] != 0 ? index[2] : 0]);
  const int u = inside[0] != 0 ? read_u : kPartBackgroundDepthMm;
  const int v = inside[2] != 0 ? read_v : kPartBackgroundDepthMm;
  return u - v;
}

// The leaf (index) of a tree that each of `count` pixels reaches: leaves[p] for origins[p]. The
// tree has split nodes (`splits`, split_count > 0). Several walks go on at once
// (part_forest.cc).
void WalkLeaves(const ProbeImage& image, const PartForestSplit* splits, const ProbeOrigin* origins,
                uint32_t count, uint32_t* leaves);
// The same, eight pixels at a time with AVX2 gathers (part_forest_avx2.cc): the same leaves.
// Returns false, having done nothing, where the processor lacks AVX2 or the image or the tree is
// too large for its 32-bit offsets.
bool WalkLeavesAvx2(const ProbeImage& image, const PartForestSplit* splits, size_t split_count,
                    const ProbeOrigin* origins, uint32_t count, uint32_t* leaves);

// A split node's offsets as Response takes them.
inline const float* Offsets(const PartForestSplit& split) {
  static_assert(offsetof(PartForestSplit, v_y) == 3 * sizeof(float), "offsets are contiguous");
  return &split.u_x;
}

}  // namespace vt::vision::part_forest_internal
