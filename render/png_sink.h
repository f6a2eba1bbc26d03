// A frame sink writing PNG files: one snapshot file (rewritten by each frame) or a numbered
// sequence in a folder (frame_00000.png, frame_00001.png, ...).
#pragma once

#include <string>

#include "render/frame_sink.h"
#include "render/png_io.h"

namespace vt::render {

class PngSink final : public FrameSink {
 public:
  // Every frame is written to `path` (the last one stays).
  static PngSink Snapshot(std::string path);
  // Frame i is written to `folder`/`prefix`NNNNN.png (i zero-padded to 5 digits). The folder
  // must exist.
  static PngSink Sequence(std::string folder, std::string prefix = "frame_");

  Status Show(const Image& frame, int64_t index) override;
  std::string_view name() const override { return "png"; }
  // The file frame `index` goes to.
  std::string PathFor(int64_t index) const;
  // kSmall by default; the kiosk's sequence writes kFast (render/png_io.h).
  void set_compression(PngCompression compression);

 private:
  PngSink(std::string path, bool sequence, std::string prefix);
  std::string path_;  // the file, or the folder of a sequence
  bool sequence_ = false;
  std::string prefix_;
  PngCompression compression_ = PngCompression::kSmall;
};

}  // namespace vt::render
