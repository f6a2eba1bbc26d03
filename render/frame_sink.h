// Where finished frames go: PNG files, the kiosk display (DRM/KMS, a Wayland window) or nowhere.
// Like kmscube's back ends, the renderer does not know which one it feeds; frames carry an index,
// not a time, so output is deterministic (STYLE.md, kmscube).
#pragma once

#include <cstdint>
#include <string_view>

#include "base/result.h"
#include "render/gl_context.h"
#include "render/image.h"
#include "render/renderer.h"
#include "render/scene.h"

namespace vt::render {

class FrameSink {
 public:
  virtual ~FrameSink() = default;
  // Takes frame number `index` (>= 0, increasing). The sink does not keep `frame`. Fails naming
  // the file or device call; the caller decides whether to go on.
  virtual Status Show(const Image& frame, int64_t index) = 0;
  // Draws `scene` with `renderer` and shows it as frame `index`. By default the frame is read
  // back into `image` (the caller's, reused from frame to frame) and handed to Show; a window
  // sink has the renderer draw straight into its window instead.
  virtual Status Present(Renderer& renderer, const Scene& scene, Image* image, int64_t index);
  // The window the renderer's GL context must be made on (GlContextOptions::window) for Present,
  // or none for the sinks that take images.
  virtual NativeWindow window() const { return {}; }
  // "png", "kms", "wayland", "none".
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
