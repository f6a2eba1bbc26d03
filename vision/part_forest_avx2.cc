// The part forest's walk eight pixels at a time with AVX2 gathers (vision/part_forest_probe.h,
// WalkLeavesAvx2), chosen at run time by PartForest::ClassifyPixels on processors that have it
// (x86-64 since 2013-2015); the portable walk serves every other. The arithmetic is Response's,
// operation for operation (multiply, then add, truncate; no fused multiply-add), so both walks
// reach the same leaves, which the tests and the part_forest_file fuzz harness check.
#include <cstddef>
#include <cstdint>

#include "vision/part_forest_probe.h"

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>
#define VT_PART_FOREST_AVX2 1
#endif

namespace vt::vision::part_forest_internal {

#ifdef VT_PART_FOREST_AVX2
namespace {

static_assert(sizeof(PartForestSplit) == 28 && offsetof(PartForestSplit, left) == 16 &&
                  offsetof(PartForestSplit, right) == 20 &&
                  offsetof(PartForestSplit, threshold_mm) == 24,
              "the gathers below read PartForestSplit at these byte offsets");

// The image as the gathers read it.
struct GatherImage {
  const int* pixels;  // depth_mm, read 32 bits at a time at byte offset 2 * index.
  __m256i width;
  // width and height with the sign bit flipped: a signed compare with them is an unsigned one.
  __m256i width_flipped;
  __m256i height_flipped;
  // The last pixel, whose 32-bit read would pass the end of the image, and its reading.
  __m256i last;
  __m256i last_reading;
};

// Eight pixels on their way down one tree.
struct Wave {
  __m256 x;  // ProbeOrigin's base and scale, one lane a pixel.
  __m256 y;
  __m256 scale_x;
  __m256 scale_y;
  __m256i node;        // < 0: the lane is at leaf ~node (or holds no pixel) and waits.
  uint32_t first = 0;  // The block's index of lane 0's pixel.
  uint32_t lanes = 0;  // Pixels in the wave, 1..8.
};

__attribute__((target("avx2"))) void StartWave(const ProbeOrigin* origins, uint32_t first,
                                               uint32_t lanes, Wave* wave) {
  alignas(32) float x[8];
  alignas(32) float y[8];
  alignas(32) float scale_x[8];
  alignas(32) float scale_y[8];
  alignas(32) int32_t node[8];
  for (uint32_t l = 0; l < 8; ++l) {
    const ProbeOrigin& origin = origins[first + (l < lanes ? l : 0)];
    x[l] = origin.base[0];
    y[l] = origin.base[1];
    scale_x[l] = origin.scale[0];
    scale_y[l] = origin.scale[1];
    node[l] = l < lanes ? 0 : -1;
  }
  wave->x = _mm256_load_ps(x);
  wave->y = _mm256_load_ps(y);
  wave->scale_x = _mm256_load_ps(scale_x);
  wave->scale_y = _mm256_load_ps(scale_y);
  wave->node = _mm256_load_si256(reinterpret_cast<const __m256i*>(node));
  wave->first = first;
  wave->lanes = lanes;
}

// ProbeDepth of the pixels at `index` where `inside`, kPartBackgroundDepthMm elsewhere.
__attribute__((target("avx2"))) inline __m256i ProbeDepths(const GatherImage& image, __m256i inside,
                                                           __m256i index) {
  const __m256i one = _mm256_set1_epi32(1);
  const __m256i at_last = _mm256_cmpeq_epi32(index, image.last);
  // Lanes outside, or at the last pixel, are not read (the gather skips them).
  const __m256i read = _mm256_andnot_si256(at_last, inside);
  __m256i raw = _mm256_mask_i32gather_epi32(_mm256_setzero_si256(), image.pixels,
                                            _mm256_slli_epi32(index, 1), read, 1);
  raw = _mm256_and_si256(raw, _mm256_set1_epi32(0xFFFF));
  raw = _mm256_blendv_epi8(raw, image.last_reading, at_last);
  // ProbeDepth: min(uint16(raw - 1), background - 1) + 1.
  const __m256i mapped = _mm256_add_epi32(
      _mm256_min_epi32(_mm256_and_si256(_mm256_sub_epi32(raw, one), _mm256_set1_epi32(0xFFFF)),
                       _mm256_set1_epi32(kPartBackgroundDepthMm - 1)),
      one);
  return _mm256_blendv_epi8(_mm256_set1_epi32(kPartBackgroundDepthMm), mapped, inside);
}

// Whether the probe at (x, y) (after the truncation and the - 1) is inside the image.
__attribute__((target("avx2"))) inline __m256i Inside(const GatherImage& image, __m256i x,
                                                      __m256i y) {
  const __m256i sign = _mm256_set1_epi32(static_cast<int>(0x80000000u));
  return _mm256_and_si256(_mm256_cmpgt_epi32(image.width_flipped, _mm256_xor_si256(x, sign)),
                          _mm256_cmpgt_epi32(image.height_flipped, _mm256_xor_si256(y, sign)));
}

// One level down for every lane not at a leaf.
__attribute__((target("avx2"))) inline void Step(const GatherImage& image, const char* splits,
                                                 Wave* wave) {
  const __m256i one = _mm256_set1_epi32(1);
  const __m256i waiting = _mm256_cmpgt_epi32(_mm256_setzero_si256(), wave->node);
  // Lanes at a leaf read node 0, and keep their leaf.
  const __m256i at = _mm256_mullo_epi32(_mm256_max_epi32(wave->node, _mm256_setzero_si256()),
                                        _mm256_set1_epi32(sizeof(PartForestSplit)));
  const float* fields = reinterpret_cast<const float*>(splits);
  const int* words = reinterpret_cast<const int*>(splits);
  const __m256 u_x = _mm256_i32gather_ps(fields, at, 1);
  const __m256 u_y = _mm256_i32gather_ps(fields + 1, at, 1);
  const __m256 v_x = _mm256_i32gather_ps(fields + 2, at, 1);
  const __m256 v_y = _mm256_i32gather_ps(fields + 3, at, 1);
  const __m256i left = _mm256_i32gather_epi32(words + 4, at, 1);
  const __m256i right = _mm256_i32gather_epi32(words + 5, at, 1);
  // The low 16 bits, sign-extended (the high ones are the struct's padding).
  const __m256i threshold =
      _mm256_srai_epi32(_mm256_slli_epi32(_mm256_i32gather_epi32(words + 6, at, 1), 16), 16);
  // As Response: base + offset * scale, truncated, - 1.
  const __m256i ux = _mm256_sub_epi32(
      _mm256_cvttps_epi32(_mm256_add_ps(wave->x, _mm256_mul_ps(u_x, wave->scale_x))), one);
  const __m256i uy = _mm256_sub_epi32(
      _mm256_cvttps_epi32(_mm256_add_ps(wave->y, _mm256_mul_ps(u_y, wave->scale_y))), one);
  const __m256i vx = _mm256_sub_epi32(
      _mm256_cvttps_epi32(_mm256_add_ps(wave->x, _mm256_mul_ps(v_x, wave->scale_x))), one);
  const __m256i vy = _mm256_sub_epi32(
      _mm256_cvttps_epi32(_mm256_add_ps(wave->y, _mm256_mul_ps(v_y, wave->scale_y))), one);
  const __m256i u_depth = ProbeDepths(image, Inside(image, ux, uy),
                                      _mm256_add_epi32(_mm256_mullo_epi32(uy, image.width), ux));
  const __m256i v_depth = ProbeDepths(image, Inside(image, vx, vy),
                                      _mm256_add_epi32(_mm256_mullo_epi32(vy, image.width), vx));
  const __m256i go_left = _mm256_cmpgt_epi32(threshold, _mm256_sub_epi32(u_depth, v_depth));
  const __m256i child = _mm256_blendv_epi8(right, left, go_left);
  wave->node = _mm256_blendv_epi8(child, wave->node, waiting);
}

__attribute__((target("avx2"))) inline bool Done(const Wave& wave) {
  return _mm256_movemask_ps(_mm256_castsi256_ps(wave.node)) == 0xFF;
}

__attribute__((target("avx2"))) void FinishWave(const Wave& wave, uint32_t* leaves) {
  alignas(32) int32_t node[8];
  _mm256_store_si256(reinterpret_cast<__m256i*>(node), wave.node);
  for (uint32_t l = 0; l < wave.lanes; ++l)
    leaves[wave.first + l] = ~static_cast<uint32_t>(node[l]);
}

__attribute__((target("avx2"))) void Walk(const ProbeImage& image, const PartForestSplit* splits,
                                          const ProbeOrigin* origins, uint32_t count,
                                          uint32_t* leaves) {
  GatherImage gather;
  gather.pixels = reinterpret_cast<const int*>(image.depth_mm);
  gather.width = _mm256_set1_epi32(image.width);
  gather.width_flipped =
      _mm256_set1_epi32(static_cast<int>(static_cast<uint32_t>(image.width) ^ 0x80000000u));
  gather.height_flipped =
      _mm256_set1_epi32(static_cast<int>(static_cast<uint32_t>(image.height) ^ 0x80000000u));
  const uint32_t last =
      static_cast<uint32_t>(image.width) * static_cast<uint32_t>(image.height) - 1;
  gather.last = _mm256_set1_epi32(static_cast<int>(last));
  gather.last_reading = _mm256_set1_epi32(image.depth_mm[last]);
  const char* nodes = reinterpret_cast<const char*>(splits);

  // Two waves, so that one's gathers wait while the other's go on (measured on the 600-image
  // model: one wave 82 ns a pixel and tree, two 52, three 53, four 76 as registers run out).
  constexpr int kWaves = 2;
  Wave waves[kWaves];
  bool busy[kWaves] = {};
  uint32_t next = 0;
  for (int w = 0; w < kWaves && next < count; ++w) {
    const uint32_t lanes = count - next < 8 ? count - next : 8;
    StartWave(origins, next, lanes, &waves[w]);
    busy[w] = true;
    next += lanes;
  }
  for (bool any = true; any;) {
    any = false;
    for (int w = 0; w < kWaves; ++w) {
      if (!busy[w]) continue;
      any = true;
      Step(gather, nodes, &waves[w]);
      if (!Done(waves[w])) continue;
      FinishWave(waves[w], leaves);
      busy[w] = next < count;
      if (busy[w]) {
        const uint32_t lanes = count - next < 8 ? count - next : 8;
        StartWave(origins, next, lanes, &waves[w]);
        next += lanes;
      }
    }
  }
}

}  // namespace
#endif

bool WalkLeavesAvx2(const ProbeImage& image, const PartForestSplit* splits, size_t split_count,
                    const ProbeOrigin* origins, uint32_t count, uint32_t* leaves) {
#ifdef VT_PART_FOREST_AVX2
  static const bool available = __builtin_cpu_supports("avx2");
  // The gathers' offsets are 32-bit: node * 28 and pixel * 2 must stay below 2^31.
  const uint64_t pixels = static_cast<uint64_t>(image.width) * static_cast<uint64_t>(image.height);
  if (!available || split_count == 0 ||
      split_count >= (uint64_t{1} << 31) / sizeof(PartForestSplit) ||
      pixels >= (uint64_t{1} << 30)) {
    return false;
  }
  Walk(image, splits, origins, count, leaves);
  return true;
#else
  (void)image;
  (void)splits;
  (void)split_count;
  (void)origins;
  (void)count;
  (void)leaves;
  return false;
#endif
}

}  // namespace vt::vision::part_forest_internal
