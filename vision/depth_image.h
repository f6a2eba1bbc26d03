// A depth frame as a depth sensor delivers it: millimetres per pixel, with the field of view that
// turns pixels into points in the sensor frame of DESIGN.md (x to the sensor's left, y up, z from
// the sensor toward the person).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace vt::vision {

// The pinhole model OpenNI2 uses for depth-to-world (CoordinateConverter): a column u maps to
// x = (u / width - 0.5) * z * 2 tan(hfov / 2), a row v to y = (0.5 - v / height) * z *
// 2 tan(vfov / 2). Column u grows with x, so the image is mirrored like Kinect's.
struct DepthIntrinsics {
  int width = 320;   // Pixels, > 0.
  int height = 240;  // Pixels, > 0.
  // Full horizontal and vertical fields of view, radians, in (0, pi). Defaults: PrimeSense /
  // Kinect v1 depth camera (58.5 x 45.6 degrees).
  double hfov_rad = 1.0210176;
  double vfov_rad = 0.7958701;

  // x / z per unit of u / width (2 tan(hfov / 2)), and y / z per unit of v / height.
  double XzFactor() const;
  double YzFactor() const;
  // The point (metres) seen at pixel (u, v) (fractional allowed) at depth z (metres).
  Eigen::Vector3d Unproject(double u, double v, double z_m) const;
  // The pixel (u, v) where `point` (metres, z > 0) projects; not clipped to the image.
  Eigen::Vector2d Project(const Eigen::Vector3d& point) const;
  // The ray through pixel (u, v) with z component 1 (a point at depth z is z times it).
  Eigen::Vector3d Ray(double u, double v) const;
};

// One depth frame: depth_mm[v * width + u] is the depth (z, not range) in millimetres at column u,
// row v; 0 means no reading (a hole).
struct DepthImage {
  DepthIntrinsics intrinsics;
  // Capture time, microseconds from the first frame of the recording or the device's clock.
  uint64_t timestamp_us = 0;
  std::vector<uint16_t> depth_mm;

  int width() const { return intrinsics.width; }
  int height() const { return intrinsics.height; }
  // A zero (all holes) image of `intrinsics`' size.
  static DepthImage Empty(const DepthIntrinsics& intrinsics, uint64_t timestamp_us = 0);
  uint16_t at(int u, int v) const { return depth_mm[static_cast<size_t>(v) * width() + u]; }
  uint16_t& at(int u, int v) { return depth_mm[static_cast<size_t>(v) * width() + u]; }
};

}  // namespace vt::vision
