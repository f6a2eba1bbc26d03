#include "render/glyph_atlas.h"

#include <ft2build.h>
#include FT_FREETYPE_H

#include <algorithm>
#include <cmath>
#include <memory>

#include "base/c_handle.h"

namespace vt::render {
namespace {

// Decodes the next code point of UTF-8 `text` at `*i`, advancing it; malformed bytes give '?'.
uint32_t NextCodePoint(const std::string& text, size_t* i) {
  const auto lead = static_cast<unsigned char>(text[(*i)++]);
  if (lead < 0x80) return lead;
  int extra = 0;
  uint32_t code = 0;
  if ((lead & 0xe0) == 0xc0) {
    extra = 1;
    code = lead & 0x1fu;
  } else if ((lead & 0xf0) == 0xe0) {
    extra = 2;
    code = lead & 0x0fu;
  } else if ((lead & 0xf8) == 0xf0) {
    extra = 3;
    code = lead & 0x07u;
  } else {
    return '?';
  }
  for (int k = 0; k < extra; ++k) {
    if (*i >= text.size()) return '?';
    const auto next = static_cast<unsigned char>(text[*i]);
    if ((next & 0xc0) != 0x80) return '?';
    code = (code << 6) | (next & 0x3fu);
    ++*i;
  }
  return code;
}

}  // namespace

const Glyph& GlyphAtlas::Find(uint32_t code_point) const {
  if (code_point >= static_cast<uint32_t>(kFirst) &&
      code_point < static_cast<uint32_t>(kFirst + kLatinCount) &&
      glyphs[code_point - kFirst].present) {
    return glyphs[code_point - kFirst];
  }
  for (size_t k = 0; k < kExtraCodePoints.size(); ++k) {
    if (kExtraCodePoints[k] == code_point && glyphs[kLatinCount + k].present) {
      return glyphs[kLatinCount + k];
    }
  }
  return glyphs['?' - kFirst];
}

Result<GlyphAtlas> BuildGlyphAtlas(const std::string& font_path, int line_height_px) {
  if (line_height_px <= 0) return Error{font_path, 0, "line height must be > 0 pixels"};
  FT_Library raw_library = nullptr;
  if (FT_Error error = FT_Init_FreeType(&raw_library); error != 0) {
    return Error{font_path, 0, "FT_Init_FreeType failed: error " + std::to_string(error)};
  }
  CHandle<FT_LibraryRec_, FT_Done_FreeType> library(raw_library);
  FT_Face raw_face = nullptr;
  if (FT_Error error = FT_New_Face(library.get(), font_path.c_str(), 0, &raw_face); error != 0) {
    return Error{font_path, 0, "FT_New_Face failed: error " + std::to_string(error)};
  }
  CHandle<FT_FaceRec_, FT_Done_Face> face(raw_face);
  // The line is the font's own line spacing (face->height), scaled to the asked height.
  const double em_px = line_height_px * static_cast<double>(face->units_per_EM) / face->height;
  GlyphAtlas atlas;
  atlas.pixel_size = std::max(1, static_cast<int>(std::lround(em_px)));
  if (FT_Error error = FT_Set_Pixel_Sizes(face.get(), 0, static_cast<FT_UInt>(atlas.pixel_size));
      error != 0) {
    return Error{font_path, 0, "FT_Set_Pixel_Sizes failed: error " + std::to_string(error)};
  }
  atlas.ascender = static_cast<int>(face->size->metrics.ascender >> 6);
  atlas.line_height = line_height_px;

  // Shelf packing into a square-ish atlas about 16 glyphs wide; one pixel of gap so linear
  // filtering never bleeds a neighbour in.
  constexpr int kGap = 1;
  atlas.width = std::max(64, 16 * (atlas.pixel_size + kGap));
  std::vector<std::vector<uint8_t>> bitmaps(GlyphAtlas::kCount);
  int pen_x = kGap;
  int pen_y = kGap;
  int shelf = 0;
  for (int k = 0; k < GlyphAtlas::kCount; ++k) {
    const auto code =
        k < GlyphAtlas::kLatinCount
            ? static_cast<FT_ULong>(GlyphAtlas::kFirst + k)
            : static_cast<FT_ULong>(GlyphAtlas::kExtraCodePoints[k - GlyphAtlas::kLatinCount]);
    const FT_UInt index = FT_Get_Char_Index(face.get(), code);
    if (index == 0 || FT_Load_Glyph(face.get(), index, FT_LOAD_RENDER) != 0) continue;
    const FT_GlyphSlot slot = face->glyph;
    Glyph& glyph = atlas.glyphs[k];
    glyph.present = true;
    glyph.width = static_cast<int>(slot->bitmap.width);
    glyph.height = static_cast<int>(slot->bitmap.rows);
    glyph.bearing_x = slot->bitmap_left;
    glyph.bearing_y = slot->bitmap_top;
    glyph.advance = static_cast<int>(slot->advance.x >> 6);
    if (pen_x + glyph.width + kGap > atlas.width) {
      pen_x = kGap;
      pen_y += shelf + kGap;
      shelf = 0;
    }
    glyph.x = pen_x;
    glyph.y = pen_y;
    pen_x += glyph.width + kGap;
    shelf = std::max(shelf, glyph.height);
    auto& bitmap = bitmaps[k];
    bitmap.resize(static_cast<size_t>(glyph.width) * glyph.height);
    for (int row = 0; row < glyph.height; ++row) {
      std::copy_n(slot->bitmap.buffer + row * slot->bitmap.pitch, glyph.width,
                  bitmap.data() + static_cast<size_t>(row) * glyph.width);
    }
  }
  atlas.height = pen_y + shelf + kGap;
  atlas.coverage.assign(static_cast<size_t>(atlas.width) * atlas.height, 0);
  for (int k = 0; k < GlyphAtlas::kCount; ++k) {
    const Glyph& glyph = atlas.glyphs[k];
    for (int row = 0; row < glyph.height; ++row) {
      std::copy_n(
          bitmaps[k].data() + static_cast<size_t>(row) * glyph.width, glyph.width,
          atlas.coverage.data() + static_cast<size_t>(glyph.y + row) * atlas.width + glyph.x);
    }
  }
  if (!atlas.glyphs['?' - GlyphAtlas::kFirst].present) {
    return Error{font_path, 0, "the font has no '?' glyph"};
  }
  return atlas;
}

int TextWidth(const GlyphAtlas& atlas, const std::string& text) {
  int width = 0;
  for (size_t i = 0; i < text.size();) width += atlas.Find(NextCodePoint(text, &i)).advance;
  return width;
}

void LayoutText(const GlyphAtlas& atlas, const std::string& text, double x, double y,
                TextDrawable::Align align, std::vector<GlyphQuad>* quads) {
  const int width = TextWidth(atlas, text);
  double pen = x;
  if (align == TextDrawable::Align::kCentre) pen -= width / 2.0;
  if (align == TextDrawable::Align::kRight) pen -= width;
  pen = std::round(pen);  // whole pixels keep the glyphs crisp
  const double baseline = std::round(y) + atlas.ascender;
  const auto inv_w = 1.0f / static_cast<float>(atlas.width);
  const auto inv_h = 1.0f / static_cast<float>(atlas.height);
  for (size_t i = 0; i < text.size();) {
    const Glyph& glyph = atlas.Find(NextCodePoint(text, &i));
    if (glyph.width > 0 && glyph.height > 0) {
      const auto x0 = static_cast<float>(pen + glyph.bearing_x);
      const auto y0 = static_cast<float>(baseline - glyph.bearing_y);
      quads->push_back(GlyphQuad{
          x0, y0, x0 + static_cast<float>(glyph.width), y0 + static_cast<float>(glyph.height),
          static_cast<float>(glyph.x) * inv_w, static_cast<float>(glyph.y) * inv_h,
          static_cast<float>(glyph.x + glyph.width) * inv_w,
          static_cast<float>(glyph.y + glyph.height) * inv_h});
    }
    pen += glyph.advance;
  }
}

}  // namespace vt::render
