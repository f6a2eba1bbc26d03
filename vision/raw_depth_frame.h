// Real depth frames stored as bare little-endian uint16 millimetres, row-major, top row first (the
// format of ../shared/data/depth-real: RealSense and OpenNI frames of real people), turned into
// the DepthImage the tracker reads.
#pragma once

#include <string>

#include "base/result.h"
#include "vision/depth_image.h"

namespace vt::vision {

struct RawDepthFrameLayout {
  int width = 640, height = 480;
  // Pinhole focal lengths, pixels. The principal point is taken as the image centre
  // (DepthIntrinsics has none): within 6 px for the frames of depth-real.
  double fx = 525.0, fy = 525.0;
  // Whether the sensor delivered a mirrored image, as a Kinect does. DepthImage is mirrored
  // (column u grows toward the sensor's left), so a true camera view is flipped left to right.
  bool mirrored = false;
};

// Reads `path`, which must hold exactly width * height values. Errors name the file and say
// what size it has and should have.
Result<DepthImage> ReadRawDepthFrame(const std::string& path, const RawDepthFrameLayout& layout);

// The column of `image` (as ReadRawDepthFrame returns it) that column `u` of the file became.
inline int ImageColumnOfFileColumn(const RawDepthFrameLayout& layout, int u) {
  return layout.mirrored ? u : layout.width - 1 - u;
}

}  // namespace vt::vision
