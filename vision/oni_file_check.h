// Our own check of an OpenNI2 recording (.oni) before OpenNI2's file driver sees it: the driver
// trusts the sizes and offsets in the file (it reads a record's declared size into a fixed
// buffer, allocates per the header's node count, follows seek-table positions), so a bad file
// must be refused here, not crashed on inside the library.
//
// What is accepted is what the product records and plays (vision/oni_writer.h; the "NI10"
// format of OpenNI2's recorder, Source/Core/OniDataRecords.h), checked in full:
//   - the header: magic "NI10", version 1.0.1.0 (the 64-bit layout Debian's OpenNI2 writes and
//     plays), a max node id of at most kOniMaxNodeId;
//   - every record from byte 24 to the end record, which must close the file: magic "NIR\0", a
//     known type, fields of at least the 28-byte header and at most kOniMaxFieldsSize bytes that
//     decode exactly (names NUL-terminated, at most 80 bytes), a payload inside the file, a node
//     id within the header's, an undo position of 0 or an earlier record's start;
//   - one stream: a depth node, uncompressed ("NONE" codec), with before its state-ready record
//     a video mode (xnMapOutputMode, at most 1600x1200, 1..120 fps), the millimetre pixel format
//     (oniPixelFormat 100) and a cropping record inside the frame; a field of view, when given,
//     in (0, pi) rad;
//   - its frames: numbered 1, 2, ... in order, timestamps non-decreasing, each payload exactly
//     width x height x 2 bytes, as many as its node-added and data-begin records say (at least
//     one); a seek table, when present, of exactly frames + 1 entries pointing at those frames,
//     and at the position the node-added record gives.
// Errors name the file, the byte offset and the record ("rec.oni: byte 1234, record 7 (new
// data): payload is 100 bytes, a 320x240 depth frame is 153600").
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "base/result.h"

namespace vt::vision {

// Node ids above this are refused: the driver allocates per node up to the header's max id.
inline constexpr uint32_t kOniMaxNodeId = 64;
// A record's fields (its header included) above this many bytes are refused; the driver reads
// them into a fixed buffer, and the product's largest is under 200 bytes.
inline constexpr uint32_t kOniMaxFieldsSize = 4096;

// What a recording that passed the check holds.
struct OniFileSummary {
  // The depth stream's frame size, pixels, and nominal rate, frames per second.
  int width = 0;
  int height = 0;
  int fps = 0;
  // Depth frames in the file, at least 1.
  int frames = 0;
  // Total bytes checked (the file's size).
  uint64_t bytes = 0;
};

// Checks a recording held in memory; `file` is what errors name.
Result<OniFileSummary> CheckOniBytes(std::span<const uint8_t> bytes, std::string_view file);
// Checks the recording at `path`, reading only record headers and fields (frame payloads are
// skipped, so a long recording is not loaded). Errors name `path`.
Result<OniFileSummary> CheckOniFile(const std::string& path);

}  // namespace vt::vision
