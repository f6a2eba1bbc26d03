// PNG files of frames (libpng): what the PNG sink writes and the image tests read back.
#pragma once

#include <string>

#include "base/result.h"
#include "render/image.h"

namespace vt::render {

// How hard the encoder works. kSmall: zlib level 3 with libpng's adaptive filter choice (the
// docs' pictures, the test references). kFast: level 1 and the Sub filter only, for frames the
// kiosk writes as they are drawn (BENCHMARKS.md: a 1280x720 frame in a fraction of the time,
// for a somewhat larger file).
enum class PngCompression { kSmall, kFast };

// Writes `image` to `path` as an 8-bit RGBA PNG. The error names the file and the cause.
Status WritePng(const Image& image, const std::string& path,
                PngCompression compression = PngCompression::kSmall);

// Reads any 8-bit or 16-bit PNG at `path` as 8-bit RGBA (palette, grey and missing alpha are
// expanded). The error names the file and the cause.
Result<Image> ReadPng(const std::string& path);

}  // namespace vt::render
