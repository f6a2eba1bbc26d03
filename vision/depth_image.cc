#include "vision/depth_image.h"

#include <cmath>

namespace vt::vision {

double DepthIntrinsics::XzFactor() const { return 2.0 * std::tan(hfov_rad / 2.0); }
double DepthIntrinsics::YzFactor() const { return 2.0 * std::tan(vfov_rad / 2.0); }

Eigen::Vector3d DepthIntrinsics::Ray(double u, double v) const {
  return {(u / width - 0.5) * XzFactor(), (0.5 - v / height) * YzFactor(), 1.0};
}

Eigen::Vector3d DepthIntrinsics::Unproject(double u, double v, double z_m) const {
  return Ray(u, v) * z_m;
}

Eigen::Vector2d DepthIntrinsics::Project(const Eigen::Vector3d& point) const {
  return {(point.x() / (point.z() * XzFactor()) + 0.5) * width,
          (0.5 - point.y() / (point.z() * YzFactor())) * height};
}

DepthImage DepthImage::Empty(const DepthIntrinsics& intrinsics, uint64_t timestamp_us) {
  DepthImage image;
  image.intrinsics = intrinsics;
  image.timestamp_us = timestamp_us;
  image.depth_mm.assign(static_cast<size_t>(intrinsics.width) * intrinsics.height, 0);
  return image;
}

}  // namespace vt::vision
