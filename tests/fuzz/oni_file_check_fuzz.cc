// The .oni check (vision/oni_file_check.h) on arbitrary bytes. Invariants: a refusal names the file
// and a byte offset inside it; an accepted file's summary is sane (a depth frame size the
// driver's buffer holds, at least one frame, every frame's bytes inside the file), and no strict
// prefix of an accepted file is accepted (its end record must close it).
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "fuzz_support.h"
#include "vision/oni_file_check.h"

namespace {

constexpr char kFile[] = "fuzz.oni";

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::span<const uint8_t> bytes(data, size);
  const auto summary = vt::vision::CheckOniBytes(bytes, kFile);
  if (!summary.ok()) {
    vt::fuzz::CheckError(summary.error(), kFile);
    const std::string& reason = summary.error().reason;
    VT_FUZZ_CHECK(reason.rfind("byte ", 0) == 0, "no byte offset: " + reason);
    const unsigned long long offset = std::stoull(reason.substr(5));
    VT_FUZZ_CHECK(offset <= size, "offset past the end: " + reason);
    return 0;
  }
  VT_FUZZ_CHECK(summary->width >= 1 && summary->width <= 1600, "width");
  VT_FUZZ_CHECK(summary->height >= 1 && summary->height <= 1200, "height");
  VT_FUZZ_CHECK(summary->fps >= 1 && summary->fps <= 120, "fps");
  VT_FUZZ_CHECK(summary->frames >= 1, "no frames");
  VT_FUZZ_CHECK(summary->bytes == size, "size");
  const uint64_t frame_bytes =
      uint64_t{2} * static_cast<uint64_t>(summary->width) * static_cast<uint64_t>(summary->height);
  VT_FUZZ_CHECK(frame_bytes * static_cast<uint64_t>(summary->frames) <= size,
                "frames larger than the file");
  VT_FUZZ_CHECK(!vt::vision::CheckOniBytes(bytes.first(size / 2), kFile).ok(), "half accepted");
  VT_FUZZ_CHECK(!vt::vision::CheckOniBytes(bytes.first(size - 1), kFile).ok(), "prefix accepted");
  return 0;
}
