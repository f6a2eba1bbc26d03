// The offscreen GL context: one RAII object that owns an EGL context (device platform or Mesa's
// surfaceless platform) or an OSMesa context, and the GL entry-point table loaded for it.
//
// Nothing needs a window or a display server: the renderer draws into its own framebuffer object
// and reads the pixels back. Like Magnum's WindowlessEglApplication, it prefers the EGL device
// platform, falls back to the surfaceless platform and then to OSMesa (STYLE.md, Magnum).
#pragma once

#include <memory>
#include <string>
#include <string_view>

#include "base/result.h"
#include "render/gl_api.h"
#include "render/render_options.h"

namespace vt::render {

// Which GL flavour the context speaks; the renderer's shaders are written for both.
enum class GlProfile {
  kAuto,    // desktop OpenGL 3.3 core, else OpenGL ES 3.0 (EGL only)
  kCore33,  // desktop OpenGL 3.3 core profile
  kGles3,   // OpenGL ES 3.0 (EGL only; OSMesa has no ES)
};

// The inverse of GlBackendName; an error names the unknown word and the known ones.
Result<GlBackend> ParseGlBackend(std::string_view name);

struct GlContextOptions {
  GlBackend backend = GlBackend::kAuto;
  GlProfile profile = GlProfile::kAuto;
};

// Move-only owner of one current-able GL context. A moved-from context is empty (valid() false)
// and must not be used.
class GlContext {
 public:
  // Creates the context and makes it current on the calling thread. The error names the EGL or
  // OSMesa call that failed and its error (for kAuto, every back end tried).
  static Result<GlContext> TryCreate(const GlContextOptions& options = {});
  // As TryCreate, throwing std::runtime_error with the same message (for start-up).
  static GlContext Create(const GlContextOptions& options = {});

  GlContext(GlContext&& other) noexcept;
  GlContext& operator=(GlContext&& other) noexcept;
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;
  ~GlContext();

  bool valid() const { return state_ != nullptr; }
  // The back end actually in use (never kAuto).
  GlBackend backend() const;
  // True for an OpenGL ES context (shaders then need "#version 300 es").
  bool is_gles() const;
  // The entry points, valid while this context is current.
  const GlApi& gl() const;
  // GL_RENDERER and GL_VERSION, e.g. "llvmpipe (LLVM 15.0.6, 256 bits); 4.5 (Core Profile)".
  std::string description() const;
  // Makes this context current on the calling thread (needed when several exist in one thread).
  Status MakeCurrent() const;

  // The handles behind the context; defined in gl_context.cc, public only so that its helpers
  // there can fill one in.
  struct State;

 private:
  explicit GlContext(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

}  // namespace vt::render
