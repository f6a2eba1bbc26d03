// The GL renderer: draws a Scene (render/scene.h) into a caller-owned RGBA image through an
// offscreen framebuffer of its own GL context, or into a window (the Wayland kiosk's).
//
// One Renderer owns the context, the shaders, the unit meshes, the glyph atlases and the
// framebuffers. Draw is allocation-free after the first frame of a given scene shape (the
// instance and glyph buffers keep their capacity; a new text size builds its atlas once).
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "base/result.h"
#include "render/gl_context.h"
#include "render/glyph_atlas.h"
#include "render/image.h"
#include "render/scene.h"

namespace vt::render {

struct RendererOptions {
  int width = kKioskWidth;    // pixels, in [16, 8192]
  int height = kKioskHeight;  // pixels, in [16, 8192]
  GlContextOptions context;
  // Multisample anti-aliasing samples, 0 or 1 for none; clamped to what the context offers.
  int samples = kPictureSamples;
  // TrueType fonts for TextDrawable (regular and bold).
  std::string font_path = kDejaVuSans;
  std::string bold_font_path = kDejaVuSansBold;
};

class Renderer {
 public:
  // Makes the context and every GL resource. The error names the EGL/OSMesa/GL step that
  // failed (a shader's compile log, an incomplete framebuffer, a missing font).
  static Result<Renderer> TryCreate(const RendererOptions& options = {});
  // As TryCreate, throwing std::runtime_error with the same message (for start-up).
  static Renderer Create(const RendererOptions& options = {});

  Renderer(Renderer&& other) noexcept;
  Renderer& operator=(Renderer&& other) noexcept;
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;
  ~Renderer();

  // Draws `scene` and reads it back into `image` (resized to width() x height(), rows top
  // first). The context must be current on this thread (it is after creation; see
  // context().MakeCurrent()). Fails on a GL error. A text whose font cannot be opened is left
  // out (said once on stderr; font_failure()), so the rest of the screen still shows.
  Status Draw(const Scene& scene, Image* image);
  // Draws `scene` into the window the context was made on (RendererOptions::context.window; the
  // Wayland sink's) and swaps buffers, which hands the frame to the compositor: no read-back.
  // A window of `window_width` x `window_height` pixels (>= 1) of the frame's size is drawn into
  // directly when there is no MSAA; otherwise the frame is drawn offscreen and fitted into the
  // window by FitCentred (render/letterbox.h). Fails on a GL or EGL error, or for a context
  // without a window.
  Status DrawToWindow(const Scene& scene, int window_width, int window_height);

  // The first font that could not be opened (its file and the FreeType call), if any.
  const std::optional<Error>& font_failure() const;

  int width() const;
  int height() const;
  // The MSAA samples in use (0: none).
  int samples() const;
  const GlContext& context() const;

  // The renderer's GL objects and buffers; defined in renderer.cc.
  struct State;

 private:
  explicit Renderer(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

}  // namespace vt::render
