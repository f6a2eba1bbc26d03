// Where finished frames go: PNG files, the kiosk display (DRM/KMS) or nowhere. Like kmscube's
// back ends, the renderer does not know which one it feeds; frames carry an index, not a time,
// so output is deterministic (STYLE.md, kmscube).
#pragma once

#include <cstdint>
#include <string_view>

#include "base/result.h"
#include "render/image.h"

namespace vt::render {

class FrameSink {
 public:
  virtual ~FrameSink() = default;
  // Takes frame number `index` (>= 0, increasing). The sink does not keep `frame`. Fails naming
  // the file or device call; the caller decides whether to go on.
  virtual Status Show(const Image& frame, int64_t index) = 0;
  // "png", "kms", "none".
  virtual std::string_view name() const = 0;
};

// Drops every frame (the daemon without a display, benchmarks); counts them.
class NullSink final : public FrameSink {
 public:
  Status Show(const Image& frame, int64_t index) override;
  std::string_view name() const override { return "none"; }
  // Frames shown so far.
  int64_t frames() const { return frames_; }

 private:
  int64_t frames_ = 0;
};

}  // namespace vt::render
