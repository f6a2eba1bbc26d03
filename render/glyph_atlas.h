// Text without GL: one font at one pixel size (render/font_face.h: HarfBuzz shaping, FreeType
// rasterising) and the single-channel atlas of the glyphs drawn with it so far, keyed by glyph
// id and grown on demand, so any text the font covers can be drawn. LayoutText turns a
// TextDrawable's text into textured screen quads; the renderer uploads the atlas as a texture
// (again whenever generation() changes) and draws the quads.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "base/result.h"
#include "render/font_face.h"
#include "render/scene.h"

namespace vt::render {

// The fonts Debian's fonts-dejavu-core installs: Latin (with all of Western and Central
// Europe's accents), Greek and Cyrillic.
inline constexpr const char* kDejaVuSans = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
inline constexpr const char* kDejaVuSansBold =
    "/usr/share/fonts/truetype/dejavu/DejaVuSans-Bold.ttf";

// One glyph's place in the atlas and its metrics, pixels.
struct Glyph {
  int x = 0, y = 0, width = 0, height = 0;  // rectangle in the atlas, y down
  int bearing_x = 0;                        // origin to the bitmap's left edge
  int bearing_y = 0;                        // baseline up to the bitmap's top edge
};

class GlyphAtlas {
 public:
  int pixel_size() const { return face_.pixel_size(); }  // the em size, pixels
  int ascender() const { return face_.ascender(); }      // baseline to the line's top, pixels
  int line_height() const { return line_height_; }
  int width() const { return width_; }  // atlas size, pixels
  int height() const { return height_; }
  // width() * height() bytes, row 0 the top.
  const std::vector<uint8_t>& coverage() const { return coverage_; }
  // Changes whenever a glyph is added (the texture must be uploaded again).
  int64_t generation() const { return generation_; }
  // Glyphs rasterised so far.
  size_t glyph_count() const { return glyphs_.size(); }

  // The glyph of `glyph_id`, rasterised into the atlas the first time.
  const Glyph& Add(uint32_t glyph_id);
  // `text` shaped (render/font_face.h); the result is valid until the next call.
  const std::vector<ShapedGlyph>& Shape(std::string_view text);

 private:
  friend Result<GlyphAtlas> BuildGlyphAtlas(const std::string& font_path, int line_height_px);
  explicit GlyphAtlas(FontFace face, int line_height_px);

  FontFace face_;
  int line_height_ = 0;
  int width_ = 0, height_ = 0;
  std::vector<uint8_t> coverage_;
  std::unordered_map<uint32_t, Glyph> glyphs_;
  int64_t generation_ = 0;
  // Shelf packing: the next free spot and the current shelf's height.
  int pen_x_ = 0, pen_y_ = 0, shelf_ = 0;
  std::vector<ShapedGlyph> shaped_;
  GlyphBitmap bitmap_;
};

// Opens `font_path` so that one line is `line_height_px` (> 0) pixels high, with an empty atlas.
// The error names the FreeType call and the font file.
Result<GlyphAtlas> BuildGlyphAtlas(const std::string& font_path, int line_height_px);

// One textured quad: screen pixels (x right, y down) and atlas texture coordinates [0, 1].
struct GlyphQuad {
  float x0, y0, x1, y1;
  float u0, v0, u1, v1;
};

// The width of `text` (UTF-8) set in `atlas`, pixels (its shaped advances).
int TextWidth(GlyphAtlas& atlas, std::string_view text);

// Where laid-out text went, pixels: the left and right of its widest line, its top, and its
// lines (each line_height() high).
struct TextExtent {
  double left = 0, right = 0, top = 0;
  int lines = 0;
};

// Appends the quads of `text` anchored at pixel (`x`, `y`) (y the first line's top, x as `align`
// says) to `quads`, adding its glyphs to the atlas first. With `max_width_px` > 0 the text
// breaks at spaces into lines no wider (a word wider than that stays whole); each line is
// aligned by itself. Allocation-free when `quads` has the capacity and the glyphs are in the
// atlas.
TextExtent LayoutText(GlyphAtlas& atlas, std::string_view text, double x, double y,
                      TextDrawable::Align align, std::vector<GlyphQuad>* quads,
                      double max_width_px = 0);

}  // namespace vt::render
