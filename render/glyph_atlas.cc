#include "render/glyph_atlas.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace vt::render {
namespace {

// One pixel between glyphs, so linear filtering never bleeds a neighbour in.
constexpr int kGap = 1;

}  // namespace

GlyphAtlas::GlyphAtlas(FontFace face, int line_height_px)
    : face_(std::move(face)), line_height_(line_height_px) {
  // About 16 glyphs a row; rows are added as glyphs come.
  width_ = std::max(64, 16 * (face_.pixel_size() + kGap));
  pen_x_ = kGap;
  pen_y_ = kGap;
}

const Glyph& GlyphAtlas::Add(uint32_t glyph_id) {
  if (auto it = glyphs_.find(glyph_id); it != glyphs_.end()) return it->second;
  Glyph glyph;
  if (face_.Rasterise(glyph_id, &bitmap_)) {
    glyph.width = std::min(bitmap_.width, width_ - 2 * kGap);
    glyph.height = bitmap_.height;
    glyph.bearing_x = bitmap_.bearing_x;
    glyph.bearing_y = bitmap_.bearing_y;
  }
  if (pen_x_ + glyph.width + kGap > width_) {
    pen_x_ = kGap;
    pen_y_ += shelf_ + kGap;
    shelf_ = 0;
  }
  glyph.x = pen_x_;
  glyph.y = pen_y_;
  pen_x_ += glyph.width + kGap;
  shelf_ = std::max(shelf_, glyph.height);
  // Rows are appended: the width is fixed, so the glyphs already placed keep their bytes.
  const int needed = pen_y_ + shelf_ + kGap;
  if (needed > height_) {
    height_ = needed;
    coverage_.resize(static_cast<size_t>(width_) * height_, 0);
  }
  for (int row = 0; row < glyph.height; ++row) {
    std::copy_n(bitmap_.coverage.data() + static_cast<size_t>(row) * bitmap_.width, glyph.width,
                coverage_.data() + static_cast<size_t>(glyph.y + row) * width_ + glyph.x);
  }
  ++generation_;
  return glyphs_.emplace(glyph_id, glyph).first->second;
}

const std::vector<ShapedGlyph>& GlyphAtlas::Shape(std::string_view text) {
  face_.Shape(text, &shaped_);
  return shaped_;
}

Result<GlyphAtlas> BuildGlyphAtlas(const std::string& font_path, int line_height_px) {
  auto face = FontFace::Open(font_path, line_height_px);
  if (!face) return face.error();
  return GlyphAtlas(std::move(*face), line_height_px);
}

int TextWidth(GlyphAtlas& atlas, std::string_view text) {
  double width = 0;
  for (const ShapedGlyph& g : atlas.Shape(text)) width += g.x_advance;
  return static_cast<int>(std::lround(width));
}

TextExtent LayoutText(GlyphAtlas& atlas, std::string_view text, double x, double y,
                      TextDrawable::Align align, std::vector<GlyphQuad>* quads,
                      double max_width_px) {
  const std::vector<ShapedGlyph>& shaped = atlas.Shape(text);
  // Every glyph in first: a glyph added later could grow the atlas under the texture
  // coordinates already computed.
  for (const ShapedGlyph& g : shaped) atlas.Add(g.glyph_id);
  const auto inv_w = 1.0f / static_cast<float>(std::max(1, atlas.width()));
  const auto inv_h = 1.0f / static_cast<float>(std::max(1, atlas.height()));
  auto is_space = [&](const ShapedGlyph& g) {
    return g.cluster < text.size() && text[g.cluster] == ' ';
  };
  TextExtent extent;
  extent.top = std::round(y);
  extent.left = x;
  extent.right = x;
  size_t begin = 0;
  while (begin < shaped.size()) {
    // The line: as many glyphs as fit, ending before a space; at least one word.
    size_t end = begin;
    double width = 0, width_at_break = 0;
    size_t last_break = begin;
    for (size_t i = begin; i < shaped.size(); ++i) {
      if (is_space(shaped[i])) {
        last_break = i;
        width_at_break = width;
      }
      width += shaped[i].x_advance;
      end = i + 1;
      if (max_width_px > 0 && width > max_width_px && last_break > begin) {
        end = last_break;
        width = width_at_break;
        break;
      }
    }
    double pen = x;
    if (align == TextDrawable::Align::kCentre) pen -= std::round(width) / 2.0;
    if (align == TextDrawable::Align::kRight) pen -= std::round(width);
    pen = std::round(pen);  // whole pixels keep the glyphs crisp
    extent.left = extent.lines == 0 ? pen : std::min(extent.left, pen);
    extent.right = extent.lines == 0 ? pen + width : std::max(extent.right, pen + width);
    const double baseline = extent.top + extent.lines * atlas.line_height() + atlas.ascender();
    for (size_t i = begin; i < end; ++i) {
      const ShapedGlyph& g = shaped[i];
      const Glyph& glyph = atlas.Add(g.glyph_id);
      if (glyph.width > 0 && glyph.height > 0) {
        // The bitmap was rasterised at a whole-pixel origin: placed on one it stays crisp.
        const auto x0 = static_cast<float>(std::round(pen + g.x_offset) + glyph.bearing_x);
        const auto y0 = static_cast<float>(std::round(baseline - g.y_offset) - glyph.bearing_y);
        quads->push_back(GlyphQuad{
            x0, y0, x0 + static_cast<float>(glyph.width), y0 + static_cast<float>(glyph.height),
            static_cast<float>(glyph.x) * inv_w, static_cast<float>(glyph.y) * inv_h,
            static_cast<float>(glyph.x + glyph.width) * inv_w,
            static_cast<float>(glyph.y + glyph.height) * inv_h});
      }
      pen += g.x_advance;
    }
    ++extent.lines;
    begin = end;
    while (begin < shaped.size() && is_space(shaped[begin])) ++begin;  // the break's space
  }
  return extent;
}

}  // namespace vt::render
