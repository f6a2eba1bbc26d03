// Text without GL: FreeType rasterises a font at one pixel size into a single-channel atlas,
// and LayoutText turns a TextDrawable into textured screen quads. The renderer uploads the atlas
// as a texture and draws the quads.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "base/result.h"
#include "render/scene.h"

namespace vt::render {

// The fonts Debian's fonts-dejavu-core installs.
inline constexpr const char* kDejaVuSans = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
inline constexpr const char* kDejaVuSansBold =
    "/usr/share/fonts/truetype/dejavu/DejaVuSans-Bold.ttf";

// One glyph's place in the atlas and its metrics, pixels.
struct Glyph {
  int x = 0, y = 0, width = 0, height = 0;  // rectangle in the atlas, y down
  int bearing_x = 0;                        // pen to the bitmap's left edge
  int bearing_y = 0;                        // baseline up to the bitmap's top edge
  int advance = 0;                          // pen advance
  bool present = false;
};

// Code points 32..255 (ASCII and Latin-1) and the punctuation of kExtraCodePoints, of one font
// at one size; others draw as '?'.
struct GlyphAtlas {
  static constexpr int kFirst = 32;
  static constexpr int kLatinCount = 224;
  // Dashes, curly quotes, bullet, ellipsis, minus: what instructions are typed with.
  static constexpr std::array<uint32_t, 10> kExtraCodePoints = {
      0x2013, 0x2014, 0x2018, 0x2019, 0x201C, 0x201D, 0x2022, 0x2026, 0x2212, 0x2713};
  static constexpr int kCount = kLatinCount + static_cast<int>(kExtraCodePoints.size());
  int pixel_size = 0;  // the em size FreeType rendered at, pixels
  int ascender = 0;    // baseline to the top of the line, pixels
  int line_height = 0;
  int width = 0, height = 0;      // atlas size, pixels
  std::vector<uint8_t> coverage;  // width * height bytes, row 0 the top
  std::array<Glyph, kCount> glyphs{};

  const Glyph& Find(uint32_t code_point) const;
};

// Rasterises `font_path` so that one line is `line_height_px` (> 0) pixels high. The error names
// the FreeType call and the font file.
Result<GlyphAtlas> BuildGlyphAtlas(const std::string& font_path, int line_height_px);

// One textured quad: screen pixels (x right, y down) and atlas texture coordinates [0, 1].
struct GlyphQuad {
  float x0, y0, x1, y1;
  float u0, v0, u1, v1;
};

// The width of `text` (UTF-8) set in `atlas`, pixels.
int TextWidth(const GlyphAtlas& atlas, const std::string& text);

// Appends the quads of `text` anchored at pixel (`x`, `y`) (y the line's top, x as `align`
// says) to `quads`; allocation-free when `quads` has the capacity.
void LayoutText(const GlyphAtlas& atlas, const std::string& text, double x, double y,
                TextDrawable::Align align, std::vector<GlyphQuad>* quads);

}  // namespace vt::render
