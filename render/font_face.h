// One TrueType font at one pixel size, for text without GL: HarfBuzz shapes UTF-8 into the
// font's glyphs with their advances, offsets and kerning (any script the font covers, no
// Latin-1 limit), and FreeType rasterises a glyph by its id into a coverage bitmap.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "base/result.h"

namespace vt::render {

// One glyph of shaped text: the font's glyph id and where it goes, pixels (x right, y up).
struct ShapedGlyph {
  uint32_t glyph_id = 0;  // 0 is the font's .notdef (a character the font lacks)
  double x_advance = 0;   // pen advance after the glyph, kerning included
  double x_offset = 0;    // from the pen to the glyph's origin
  double y_offset = 0;
  uint32_t cluster = 0;  // byte offset in the text of the character(s) it draws
};

// A glyph's coverage bitmap and metrics, pixels.
struct GlyphBitmap {
  int width = 0, height = 0;
  int bearing_x = 0;              // origin to the bitmap's left edge
  int bearing_y = 0;              // baseline up to the bitmap's top edge
  std::vector<uint8_t> coverage;  // width * height bytes, row 0 the top
};

class FontFace {
 public:
  // Opens `font_path` at the em size that makes one line (the font's own line spacing)
  // `line_height_px` (> 0) pixels high. The error names the FreeType call and the font file.
  static Result<FontFace> Open(const std::string& font_path, int line_height_px);
  FontFace(FontFace&&) noexcept;
  FontFace& operator=(FontFace&&) noexcept;
  ~FontFace();

  int pixel_size() const { return pixel_size_; }  // the em, pixels
  int ascender() const { return ascender_; }      // baseline to the top of the line, pixels
  const std::string& path() const { return path_; }

  // Shapes UTF-8 `text` (malformed bytes become U+FFFD) into `out`, replacing its contents;
  // allocation-free once `out` and the shaping buffer have grown to the text.
  void Shape(std::string_view text, std::vector<ShapedGlyph>* out);
  // Rasterises glyph `glyph_id`; false when FreeType cannot (the caller draws nothing).
  bool Rasterise(uint32_t glyph_id, GlyphBitmap* out);

 private:
  struct Handles;
  FontFace() = default;
  std::unique_ptr<Handles> handles_;
  std::string path_;
  int pixel_size_ = 0;
  int ascender_ = 0;
};

}  // namespace vt::render
