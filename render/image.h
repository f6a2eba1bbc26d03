// A frame in memory: 8-bit RGBA pixels, rows top first, as the renderer reads them back and the
// frame sinks take them.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace vt::render {

struct Image {
  int width = 0;   // pixels, >= 0
  int height = 0;  // pixels, >= 0
  // width * height * 4 bytes: R, G, B, A per pixel, row 0 the top of the picture.
  std::vector<uint8_t> rgba;

  // Sets the size; keeps the buffer's capacity, so a same-size resize allocates nothing.
  void Resize(int new_width, int new_height) {
    width = new_width;
    height = new_height;
    rgba.resize(static_cast<size_t>(width) * static_cast<size_t>(height) * 4);
  }
  // The first of the four bytes of pixel (x, y), x in [0, width), y in [0, height) from the top.
  uint8_t* Pixel(int x, int y) {
    return rgba.data() + (static_cast<size_t>(y) * static_cast<size_t>(width) + x) * 4;
  }
  const uint8_t* Pixel(int x, int y) const {
    return rgba.data() + (static_cast<size_t>(y) * static_cast<size_t>(width) + x) * 4;
  }
};

}  // namespace vt::render
