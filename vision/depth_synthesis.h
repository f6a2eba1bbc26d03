// Synthetic depth: frames of a capsule body (vision/depth_body_model.h) driven by a skeleton
// stream, seen by a depth camera, with a Kinect v1-like noise model. Deterministic for a seed.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include "motion/skeleton_stream.h"
#include "vision/depth_body_model.h"
#include "vision/depth_image.h"

namespace vt::vision {

// What surrounds the body. Both surfaces are optional.
struct DepthScene {
  bool floor = true;        // A horizontal floor at floor_y_m.
  double floor_y_m = -1.3;  // Metres, sensor frame.
  bool wall = true;         // A wall facing the sensor at wall_z_m.
  double wall_z_m = 3.6;    // Metres, > 0.
};

// Kinect v1 structured-light noise (Khoshelham and Elberink 2012, "Accuracy and resolution of
// Kinect depth data": depth resolution and random error both grow with z^2).
struct KinectNoise {
  // Disparity quantisation: depth steps of kQuantisation * z^2 (metres; 2.85e-3 / m gives
  // ~1.1 cm steps at 2 m).
  double quantisation_per_m = 2.85e-3;
  // Gaussian random error sigma = sigma_per_m2 * z^2 (metres; 1.425e-3 / m: 5.7 mm at 2 m).
  double sigma_per_m = 1.425e-3;
  // Probability that a pixel on a depth edge (a neighbour more than edge_jump_m away) is a hole.
  double edge_hole_probability = 0.6;
  double edge_jump_m = 0.05;
  // Probability that any valid pixel drops out.
  double dropout_probability = 0.01;
  // Readings beyond this range (metres) are holes, as on the device.
  double max_range_m = 4.5;
};

// The capsules of the body in one frame: `positions[j]` is joint `names[j]` (Kinect v2 names),
// metres, sensor frame; joints with tracked[j] == 0 are left out, and so is every capsule that
// needs them.
std::vector<Capsule> BodyCapsules(const std::vector<std::string>& names,
                                  const std::vector<Eigen::Vector3d>& positions,
                                  const std::vector<uint8_t>& tracked);

// Raycasts `capsules` and `scene` into a noiseless depth image of `intrinsics`.
DepthImage RenderDepth(const std::vector<Capsule>& capsules, const DepthScene& scene,
                       const DepthIntrinsics& intrinsics, uint64_t timestamp_us);

// Applies `noise` to `image` in place, drawing from `rng`.
void ApplyKinectNoise(const KinectNoise& noise, std::mt19937* rng, DepthImage* image);

struct DepthSynthesisOptions {
  DepthIntrinsics intrinsics;
  DepthScene scene;
  bool add_noise = true;
  KinectNoise noise;
  uint32_t seed = 1;
};

// One depth frame per frame of `stream` (already in the sensor frame, e.g. from
// PlaceBeforeSensor), stamped with the stream's times (microseconds from its first frame).
std::vector<DepthImage> SynthesizeDepth(const motion::SkeletonStream& stream,
                                        const DepthSynthesisOptions& options);

// `stream` translated so that its first frame's SpineBase (or the mean of its tracked joints)
// stands `distance_m` in front of the sensor and `below_m` below its axis: a recording from any
// dataset's origin becomes a person 2-2.5 m away with the upper body in view.
motion::SkeletonStream PlaceBeforeSensor(const motion::SkeletonStream& stream,
                                         double distance_m = 2.3, double below_m = 0.4);

}  // namespace vt::vision
