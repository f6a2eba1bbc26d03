#include "render/letterbox.h"

#include <cmath>
#include <cstdint>

namespace vt::render {

PixelRect FitCentred(int frame_width, int frame_height, int window_width, int window_height) {
  PixelRect fit{0, 0, window_width, window_height};
  // Compared as integers: frame_w / frame_h against window_w / window_h, no rounding.
  const int64_t frame_by_window = int64_t{frame_width} * window_height;
  const int64_t window_by_frame = int64_t{window_width} * frame_height;
  if (frame_by_window > window_by_frame) {  // wider than the window: bars above and below
    fit.height = static_cast<int>(std::lround(static_cast<double>(window_by_frame) / frame_width));
    fit.y = (window_height - fit.height) / 2;
  } else if (frame_by_window < window_by_frame) {  // narrower: bars left and right
    fit.width = static_cast<int>(std::lround(static_cast<double>(frame_by_window) / frame_height));
    fit.x = (window_width - fit.width) / 2;
  }
  return fit;
}

}  // namespace vt::render
