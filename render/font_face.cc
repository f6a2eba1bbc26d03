#include "render/font_face.h"

#include <ft2build.h>
#include FT_FREETYPE_H
#include <hb-ft.h>
#include <hb.h>

#include <algorithm>
#include <cmath>

#include "base/c_handle.h"

namespace vt::render {

struct FontFace::Handles {
  // Declared in release order's reverse: the HarfBuzz objects refer to the face, the face to
  // the library.
  CHandle<FT_LibraryRec_, FT_Done_FreeType> library;
  CHandle<FT_FaceRec_, FT_Done_Face> face;
  CHandle<hb_font_t, hb_font_destroy> font;
  CHandle<hb_buffer_t, hb_buffer_destroy> buffer;
};

FontFace::FontFace(FontFace&&) noexcept = default;
FontFace& FontFace::operator=(FontFace&&) noexcept = default;
FontFace::~FontFace() = default;

Result<FontFace> FontFace::Open(const std::string& font_path, int line_height_px) {
  if (line_height_px <= 0) return Error{font_path, 0, "line height must be > 0 pixels"};
  auto handles = std::make_unique<Handles>();
  FT_Library raw_library = nullptr;
  if (FT_Error error = FT_Init_FreeType(&raw_library); error != 0) {
    return Error{font_path, 0, "FT_Init_FreeType failed: error " + std::to_string(error)};
  }
  handles->library.reset(raw_library);
  FT_Face raw_face = nullptr;
  if (FT_Error error = FT_New_Face(raw_library, font_path.c_str(), 0, &raw_face); error != 0) {
    return Error{font_path, 0, "FT_New_Face failed: error " + std::to_string(error)};
  }
  handles->face.reset(raw_face);
  if (raw_face->units_per_EM == 0 || raw_face->height <= 0) {
    return Error{font_path, 0, "not a scalable font (no units per em or line spacing)"};
  }
  FontFace face;
  // The line is the font's own line spacing (face->height), scaled to the asked height.
  const double em_px =
      line_height_px * static_cast<double>(raw_face->units_per_EM) / raw_face->height;
  face.pixel_size_ = std::max(1, static_cast<int>(std::lround(em_px)));
  if (FT_Error error = FT_Set_Pixel_Sizes(raw_face, 0, static_cast<FT_UInt>(face.pixel_size_));
      error != 0) {
    return Error{font_path, 0, "FT_Set_Pixel_Sizes failed: error " + std::to_string(error)};
  }
  face.ascender_ = static_cast<int>(raw_face->size->metrics.ascender >> 6);
  // HarfBuzz reads the face at the size just set; it does not own the FT_Face.
  handles->font.reset(hb_ft_font_create(raw_face, nullptr));
  handles->buffer.reset(hb_buffer_create());
  if (!hb_buffer_allocation_successful(handles->buffer.get())) {
    return Error{font_path, 0, "hb_buffer_create failed: out of memory"};
  }
  face.handles_ = std::move(handles);
  face.path_ = font_path;
  return face;
}

void FontFace::Shape(std::string_view text, std::vector<ShapedGlyph>* out) {
  out->clear();
  hb_buffer_t* buffer = handles_->buffer.get();
  hb_buffer_clear_contents(buffer);
  hb_buffer_add_utf8(buffer, text.data(), static_cast<int>(text.size()), 0,
                     static_cast<int>(text.size()));
  // Direction, script and language from the text itself: one line of one script here.
  hb_buffer_guess_segment_properties(buffer);
  hb_shape(handles_->font.get(), buffer, nullptr, 0);
  unsigned int count = 0;
  const hb_glyph_info_t* info = hb_buffer_get_glyph_infos(buffer, &count);
  const hb_glyph_position_t* position = hb_buffer_get_glyph_positions(buffer, &count);
  constexpr double k26Dot6 = 1.0 / 64.0;  // hb-ft positions are FreeType's 26.6 fixed point
  for (unsigned int i = 0; i < count; ++i) {
    out->push_back(ShapedGlyph{info[i].codepoint, position[i].x_advance * k26Dot6,
                               position[i].x_offset * k26Dot6, position[i].y_offset * k26Dot6,
                               info[i].cluster});
  }
}

bool FontFace::Rasterise(uint32_t glyph_id, GlyphBitmap* out) {
  FT_Face face = handles_->face.get();
  if (FT_Load_Glyph(face, glyph_id, FT_LOAD_RENDER) != 0) return false;
  const FT_GlyphSlot slot = face->glyph;
  out->width = static_cast<int>(slot->bitmap.width);
  out->height = static_cast<int>(slot->bitmap.rows);
  out->bearing_x = slot->bitmap_left;
  out->bearing_y = slot->bitmap_top;
  out->coverage.resize(static_cast<size_t>(out->width) * out->height);
  for (int row = 0; row < out->height; ++row) {
    std::copy_n(slot->bitmap.buffer + static_cast<ptrdiff_t>(row) * slot->bitmap.pitch, out->width,
                out->coverage.data() + static_cast<size_t>(row) * out->width);
  }
  return true;
}

}  // namespace vt::render
