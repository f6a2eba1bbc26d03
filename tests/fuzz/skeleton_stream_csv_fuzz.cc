// Skeleton-stream CSV reader (motion/skeleton_stream_csv.h) on arbitrary text. Invariants: an
// error names the file, its line and the reason; a stream that parses is consistent (one
// position and tracking flag per joint and frame, t strictly increasing and finite), and the
// writer's text for it reads back to the same joints, frames and tracking and is a fixed point
// of write-after-read. The one allowed failure of that read is t no longer increasing, when two
// times closer than the format's millisecond round to the same text.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_support.h"
#include "motion/skeleton_stream_csv.h"

namespace {

constexpr char kFile[] = "fuzz.csv";

void CheckConsistent(const vt::motion::SkeletonStream& s) {
  const size_t cells = s.times.size() * s.joint_names.size();
  VT_FUZZ_CHECK(s.positions.size() == cells, "positions do not match frames x joints");
  VT_FUZZ_CHECK(s.tracked.size() == cells, "tracking flags do not match frames x joints");
  for (size_t i = 0; i < s.times.size(); ++i) {
    VT_FUZZ_CHECK(std::isfinite(s.times[i]), "non-finite t");
    VT_FUZZ_CHECK(i == 0 || s.times[i] > s.times[i - 1], "t does not increase");
  }
  for (size_t i = 0; i < cells; ++i) {
    VT_FUZZ_CHECK(s.positions[i].allFinite(), "non-finite position");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto stream = vt::motion::ParseSkeletonStreamCsv(vt::fuzz::AsText(data, size), kFile);
  if (!stream.ok()) {
    vt::fuzz::CheckError(stream.error(), kFile);
    VT_FUZZ_CHECK(stream.error().line >= 1, "error without a line: " + stream.error().Message());
    return 0;
  }
  CheckConsistent(*stream);
  const std::string text = vt::motion::FormatSkeletonStreamCsv(*stream);
  const auto again = vt::motion::ParseSkeletonStreamCsv(text, "rewritten.csv");
  if (!again.ok()) {
    VT_FUZZ_CHECK(again.error().reason.find("t must increase") != std::string::npos,
                  "the writer's text does not parse: " + again.error().Message());
    return 0;
  }
  CheckConsistent(*again);
  VT_FUZZ_CHECK(again->joint_names == stream->joint_names, "joint names changed");
  VT_FUZZ_CHECK(again->times.size() == stream->times.size(), "frame count changed");
  VT_FUZZ_CHECK(again->tracked == stream->tracked, "tracking changed");
  VT_FUZZ_CHECK(vt::motion::FormatSkeletonStreamCsv(*again) == text,
                "writing what was read back changes the text");
  return 0;
}
