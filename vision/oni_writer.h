// Writes depth frames as an OpenNI2 recording (.oni) that OpenNI2's own file driver (OniFile)
// plays: the record layout of OpenNI2's recorder (Source/Core/OniDataRecords.h, the "NI10"
// format), one uncompressed 16-bit depth stream in millimetres.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "base/result.h"
#include "vision/depth_image.h"

namespace vt::vision {

// The .oni bytes for `frames`: all of one size and field of view, timestamps (microseconds)
// non-decreasing; `fps` (1..120) is the nominal rate recorded in the video mode. The file holds
// the properties the player needs (video mode, pixel format, field of view, cropping, mirroring),
// every frame, a seek table and the end record. Errors: no frames, mismatched sizes, bad fps.
Result<std::vector<uint8_t>> EncodeOni(const std::vector<DepthImage>& frames, int fps);

// Writes EncodeOni(frames, fps) to `path`; the error names the path.
Status WriteOniFile(const std::string& path, const std::vector<DepthImage>& frames, int fps);

}  // namespace vt::vision
