// Synthetic labelled depth scenes for the part forest's tests and benchmark (vision/part_forest.h):
// flat discs and squares facing the sensor in front of a wall. Each pixel sees what the ray
// through its centre hits, exactly, so one scene rendered at 320x240 and at 640x480 differs only
// by where the pixels sample it. Deterministic for a seed (vision/seeded_draw.h).
#pragma once

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "vision/depth_image.h"
#include "vision/part_forest.h"
#include "vision/seeded_draw.h"

namespace vt::vision::test {

// The classes of RandomShapeScene: which shape, and for a disc which half (image left or right).
enum ShapeClass : uint8_t {
  kWallClass,
  kDiscLeftClass,
  kDiscRightClass,
  kSquareClass,
  kShapeClassCount
};

struct SceneShape {
  bool disc = true;
  double x_m = 0.0;  // Centre, sensor frame (x grows with the column u).
  double y_m = 0.0;
  double z_m = 2.0;                       // Depth of its plane, metres.
  double size_m = 0.2;                    // Radius of a disc, half the side of a square.
  uint8_t label_left = kDiscLeftClass;    // The label left of its centre (x < x_m) ...
  uint8_t label_right = kDiscRightClass;  // ... and right of it.
};

struct ShapeScene {
  std::vector<SceneShape> shapes;  // The nearest wins where they overlap.
  double wall_z_m = 3.6;
  uint8_t wall_label = kWallClass;
  // Per-pixel depth noise, uniform in +-noise_mm, drawn from noise_seed and the pixel (so not
  // the same at another resolution).
  double noise_mm = 0.0;
  uint32_t noise_seed = 0;
};

// 2..4 shapes of kind, depth and place drawn from `rng`, sizes within 0.14..0.18 m, wholly or
// partly in view and apart from each other in the image (so each is seen whole).
inline ShapeScene RandomShapeScene(std::mt19937* rng, const DepthIntrinsics& intrinsics = {}) {
  ShapeScene scene;
  scene.wall_z_m = UniformDraw(rng, 3.2, 4.0);
  const int shapes = 2 + static_cast<int>(PickIndex(rng, 3));
  for (int attempt = 0; attempt < 50 && static_cast<int>(scene.shapes.size()) < shapes; ++attempt) {
    SceneShape shape;
    shape.disc = PickIndex(rng, 2) == 0;
    shape.z_m = UniformDraw(rng, 1.2, 2.8);
    shape.size_m = UniformDraw(rng, 0.14, 0.18);
    shape.x_m = UniformDraw(rng, -0.4, 0.4) * intrinsics.XzFactor() * shape.z_m;
    shape.y_m = UniformDraw(rng, -0.4, 0.4) * intrinsics.YzFactor() * shape.z_m;
    if (!shape.disc) shape.label_left = shape.label_right = kSquareClass;
    // Apart: the bounding circles, as angles (x / z), do not meet.
    bool apart = true;
    for (const SceneShape& other : scene.shapes) {
      const double dx = shape.x_m / shape.z_m - other.x_m / other.z_m;
      const double dy = shape.y_m / shape.z_m - other.y_m / other.z_m;
      const double reach = 1.5 * (shape.size_m / shape.z_m + other.size_m / other.z_m);
      apart = apart && dx * dx + dy * dy > reach * reach;
    }
    if (apart) scene.shapes.push_back(shape);
  }
  return scene;
}

inline PartTrainingImage RenderShapeScene(const ShapeScene& scene,
                                          const DepthIntrinsics& intrinsics) {
  PartTrainingImage image;
  image.depth = DepthImage::Empty(intrinsics);
  image.labels.assign(image.depth.depth_mm.size(), kUnlabelledPixel);
  for (int v = 0; v < intrinsics.height; ++v) {
    for (int u = 0; u < intrinsics.width; ++u) {
      const Eigen::Vector3d ray = intrinsics.Ray(u + 0.5, v + 0.5);
      double z = scene.wall_z_m;
      uint8_t label = scene.wall_label;
      for (const SceneShape& shape : scene.shapes) {
        const double dx = ray.x() * shape.z_m - shape.x_m;
        const double dy = ray.y() * shape.z_m - shape.y_m;
        const bool inside = shape.disc
                                ? dx * dx + dy * dy <= shape.size_m * shape.size_m
                                : std::abs(dx) <= shape.size_m && std::abs(dy) <= shape.size_m;
        if (inside && shape.z_m < z) {
          z = shape.z_m;
          label = dx < 0.0 ? shape.label_left : shape.label_right;
        }
      }
      double mm = z * 1000.0;
      if (scene.noise_mm > 0.0) {
        // A hash of (seed, pixel) (SplitMix64's finaliser) as the uniform draw.
        uint64_t h =
            ((uint64_t{scene.noise_seed} << 32) | static_cast<uint32_t>(v * intrinsics.width + u)) *
            0x9E3779B97F4A7C15ull;
        h = (h ^ (h >> 30)) * 0xBF58476D1CE4E5B9ull;
        h = (h ^ (h >> 27)) * 0x94D049BB133111EBull;
        const double unit = static_cast<double>((h ^ (h >> 31)) >> 11) * 0x1.0p-53;
        mm += scene.noise_mm * (2.0 * unit - 1.0);
      }
      const size_t i = static_cast<size_t>(v) * static_cast<size_t>(intrinsics.width) + u;
      image.depth.depth_mm[i] = static_cast<uint16_t>(std::lround(mm));
      image.labels[i] = label;
    }
  }
  return image;
}

// The default camera's intrinsics at `width` x (3/4 width).
inline DepthIntrinsics SceneIntrinsics(int width) {
  DepthIntrinsics intrinsics;
  intrinsics.width = width;
  intrinsics.height = width * 3 / 4;
  return intrinsics;
}

// `count` random scenes of seed `seed` at `width` x (3/4 width).
inline std::vector<PartTrainingImage> ShapeScenes(int count, uint32_t seed, int width) {
  std::mt19937 rng(seed);
  std::vector<PartTrainingImage> images;
  for (int i = 0; i < count; ++i) {
    images.push_back(RenderShapeScene(RandomShapeScene(&rng), SceneIntrinsics(width)));
  }
  return images;
}

}  // namespace vt::vision::test
