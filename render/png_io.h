// PNG files of frames (libpng): what the PNG sink writes and the image tests read back.
#pragma once

#include <string>

#include "base/result.h"
#include "render/image.h"

namespace vt::render {

// Writes `image` to `path` as an 8-bit RGBA PNG. The error names the file and the cause.
Status WritePng(const Image& image, const std::string& path);

// Reads any 8-bit or 16-bit PNG at `path` as 8-bit RGBA (palette, grey and missing alpha are
// expanded). The error names the file and the cause.
Result<Image> ReadPng(const std::string& path);

}  // namespace vt::render
