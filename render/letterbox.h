// Where a frame goes in a window of another size: scaled to fit, its aspect kept, centred, with
// bars on two sides (letter- or pillar-box). The Wayland sink's window takes the compositor's
// size (the output's), which need not be the frame's.
#pragma once

namespace vt::render {

// A rectangle of pixels: x, y from the top-left corner; width, height >= 0.
struct PixelRect {
  int x = 0;
  int y = 0;
  int width = 0;
  int height = 0;
  bool operator==(const PixelRect&) const = default;
};

// The largest rectangle of the frame's aspect that fits in the window, centred (rounded to whole
// pixels). The frame's own size when the sizes are equal; all sizes >= 1.
PixelRect FitCentred(int frame_width, int frame_height, int window_width, int window_height);

}  // namespace vt::render
