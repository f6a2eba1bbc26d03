#include "vision/raw_depth_frame.h"

#include <cmath>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <vector>

namespace vt::vision {

Result<DepthImage> ReadRawDepthFrame(const std::string& path, const RawDepthFrameLayout& layout) {
  if (layout.width <= 0 || layout.height <= 0 || !(layout.fx > 0) || !(layout.fy > 0)) {
    return Error{path, 0, "the frame's size and focal lengths must be positive"};
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error{path, 0, "cannot open"};
  const std::vector<char> bytes((std::istreambuf_iterator<char>(in)),
                                std::istreambuf_iterator<char>());
  const size_t pixels = static_cast<size_t>(layout.width) * layout.height;
  if (bytes.size() != 2 * pixels) {
    return Error{path, 0,
                 "holds " + std::to_string(bytes.size()) + " bytes, not the " +
                     std::to_string(2 * pixels) + " of a " + std::to_string(layout.width) + "x" +
                     std::to_string(layout.height) + " frame of 16-bit depth"};
  }
  DepthIntrinsics intrinsics;
  intrinsics.width = layout.width;
  intrinsics.height = layout.height;
  intrinsics.hfov_rad = 2.0 * std::atan(0.5 * layout.width / layout.fx);
  intrinsics.vfov_rad = 2.0 * std::atan(0.5 * layout.height / layout.fy);
  DepthImage image = DepthImage::Empty(intrinsics);
  for (int v = 0; v < layout.height; ++v) {
    for (int u = 0; u < layout.width; ++u) {
      const size_t i = 2 * (static_cast<size_t>(v) * layout.width + u);
      const auto lo = static_cast<uint8_t>(bytes[i]), hi = static_cast<uint8_t>(bytes[i + 1]);
      image.at(ImageColumnOfFileColumn(layout, u), v) = static_cast<uint16_t>(lo | (hi << 8));
    }
  }
  return image;
}

}  // namespace vt::vision
