#include "render/png_sink.h"

#include <cstdio>
#include <utility>

#include "render/png_io.h"

namespace vt::render {

PngSink::PngSink(std::string path, bool sequence, std::string prefix)
    : path_(std::move(path)), sequence_(sequence), prefix_(std::move(prefix)) {}

void PngSink::set_compression(PngCompression compression) { compression_ = compression; }

PngSink PngSink::Snapshot(std::string path) { return PngSink(std::move(path), false, ""); }

PngSink PngSink::Sequence(std::string folder, std::string prefix) {
  return PngSink(std::move(folder), true, std::move(prefix));
}

std::string PngSink::PathFor(int64_t index) const {
  if (!sequence_) return path_;
  char number[32];
  std::snprintf(number, sizeof(number), "%05lld", static_cast<long long>(index));
  return path_ + "/" + prefix_ + number + ".png";
}

Status PngSink::Show(const Image& frame, int64_t index) {
  return WritePng(frame, PathFor(index), compression_);
}

}  // namespace vt::render
