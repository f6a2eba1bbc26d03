#include "render/png_io.h"

#include <png.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <vector>

#include "base/c_handle.h"

namespace vt::render {
namespace {

// libpng reports errors by longjmp; the message is kept here so the Error can carry it.
struct PngErrorState {
  char message[256] = "unknown libpng error";
};

void OnPngError(png_structp png, png_const_charp message) {
  auto* state = static_cast<PngErrorState*>(png_get_error_ptr(png));
  std::snprintf(state->message, sizeof(state->message), "%s", message);
  png_longjmp(png, 1);
}
void OnPngWarning(png_structp, png_const_charp) {}

}  // namespace

Status WritePng(const Image& image, const std::string& path, PngCompression compression) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgba.size() != static_cast<size_t>(image.width) * image.height * 4) {
    return Error{path, 0, "cannot write an empty or inconsistent image"};
  }
  UniqueFile file(std::fopen(path.c_str(), "wb"));
  if (!file) return Error{path, 0, std::string("cannot create: ") + std::strerror(errno)};
  PngErrorState error_state;
  png_structp png =
      png_create_write_struct(PNG_LIBPNG_VER_STRING, &error_state, OnPngError, OnPngWarning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (png == nullptr || info == nullptr) {
    png_destroy_write_struct(&png, &info);
    return Error{path, 0, "png_create_write_struct failed"};
  }
  // Nothing with a destructor may be created between setjmp and the libpng calls below.
  std::vector<png_bytep> rows(static_cast<size_t>(image.height));
  for (int y = 0; y < image.height; ++y) {
    rows[y] = const_cast<png_bytep>(image.Pixel(0, y));
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return Error{path, 0, std::string("libpng: ") + error_state.message};
  }
  png_init_io(png, file.get());
  const bool fast = compression == PngCompression::kFast;
  png_set_compression_level(png, fast ? 1 : 3);
  // The adaptive choice tries every filter on every row; Sub alone compresses rendered frames
  // (flat backgrounds, smooth shading) nearly as well.
  if (fast) png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB);
  // A frame is opaque: the fast encoding drops the alpha byte (a quarter less to compress).
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.width),
               static_cast<png_uint_32>(image.height), 8,
               fast ? PNG_COLOR_TYPE_RGB : PNG_COLOR_TYPE_RGB_ALPHA, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  if (fast) png_set_filler(png, 0, PNG_FILLER_AFTER);
  png_write_image(png, rows.data());
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  if (std::fflush(file.get()) != 0) {
    return Error{path, 0, std::string("write failed: ") + std::strerror(errno)};
  }
  return {};
}

Result<Image> ReadPng(const std::string& path) {
  UniqueFile file(std::fopen(path.c_str(), "rb"));
  if (!file) return Error{path, 0, std::string("cannot open: ") + std::strerror(errno)};
  PngErrorState error_state;
  png_structp png =
      png_create_read_struct(PNG_LIBPNG_VER_STRING, &error_state, OnPngError, OnPngWarning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (png == nullptr || info == nullptr) {
    png_destroy_read_struct(&png, &info, nullptr);
    return Error{path, 0, "png_create_read_struct failed"};
  }
  Image image;
  std::vector<png_bytep> rows;
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    return Error{path, 0, std::string("not a readable PNG: ") + error_state.message};
  }
  png_init_io(png, file.get());
  png_read_info(png, info);
  png_set_expand(png);
  png_set_strip_16(png);
  png_set_gray_to_rgb(png);
  png_set_add_alpha(png, 0xff, PNG_FILLER_AFTER);
  png_read_update_info(png, info);
  image.Resize(static_cast<int>(png_get_image_width(png, info)),
               static_cast<int>(png_get_image_height(png, info)));
  rows.resize(static_cast<size_t>(image.height));
  for (int y = 0; y < image.height; ++y) rows[y] = image.Pixel(0, y);
  png_read_image(png, rows.data());
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  return image;
}

}  // namespace vt::render
