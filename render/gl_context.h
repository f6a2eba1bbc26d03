// The offscreen GL context: one RAII object that owns an EGL context (device platform or Mesa's
// surfaceless platform) or an OSMesa context, and the GL entry-point table loaded for it.
//
// Nothing needs a window or a display server: the renderer draws into its own framebuffer object
// and reads the pixels back. Like Magnum's WindowlessEglApplication, it prefers the EGL device
// platform, falls back to the surfaceless platform and then to OSMesa (STYLE.md, Magnum). The
// exceptions are a window sink's contexts, current on a surface of the sink's window so frames
// reach it without a read-back: EGL on the compositor's display (the Wayland kiosk window), or EGL
// on the GBM device of the KMS sink's card, drawing into its scanout buffers (as kmscube does).
#pragma once

#include <cstdint>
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

// A native window for the context to draw into (render/wayland_sink.h and render/kms_sink.h make
// one: a Wayland window or a GBM surface); empty for the offscreen contexts. The window and its
// connection or device must outlive the context.
struct NativeWindow {
  void* wayland_display = nullptr;  // wl_display*: the connection to the compositor
  void* wayland_window = nullptr;   // wl_egl_window*: on the sink's wl_surface
  void* gbm_device = nullptr;       // gbm_device*: on the KMS sink's card
  void* gbm_surface = nullptr;      // gbm_surface*: the sink's scanout buffers
  // The GBM surface's DRM fourcc (XRGB8888): the EGL config must have it as its native visual.
  uint32_t gbm_format = 0;
  bool empty() const { return wayland_window == nullptr && gbm_surface == nullptr; }
  bool is_gbm() const { return gbm_surface != nullptr; }
};

// Whether EGL draws into GBM surfaces of `gbm_device` (a gbm_device*) in `format` (a DRM fourcc):
// its display (EGL_PLATFORM_GBM_KHR) initialises and has a window config of that native visual
// for OpenGL 3.3 or ES 3. The KMS sink asks before it offers its window, and falls back to dumb
// buffers when not (a driver without EGL GBM support). On success the display stays initialised
// for the context made on the window; the error names the EGL call.
Status CheckGbmWindowSupport(void* gbm_device, uint32_t format);
// Terminates `gbm_device`'s EGL display, if any, before the device is destroyed: Mesa finds a
// display by the native display's address, so one left initialised would be handed to the next
// device malloc places there. No context may be left on it.
void TerminateGbmDisplay(void* gbm_device);

struct GlContextOptions {
  // kAuto, or the window's own back end when `window` is set: kEglWayland for a Wayland window,
  // kEglGbm for a GBM surface (the only back ends that draw into one).
  GlBackend backend = GlBackend::kAuto;
  GlProfile profile = GlProfile::kAuto;
  NativeWindow window;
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
  // Shows the window's back buffer (eglSwapBuffers: on Wayland, attach, damage and commit; on
  // GBM, the drawn buffer becomes the surface's front, for the sink to lock and flip). Does not
  // wait for the display (on Wayland swap interval 0: the sink paces frames with frame callbacks;
  // on GBM the sink's page flips do). Fails for an offscreen context, naming the EGL error
  // otherwise.
  Status SwapBuffers() const;
  // The EGL_NATIVE_VISUAL_ID of a window context's config (on GBM the DRM fourcc of its buffers,
  // the window's gbm_format), 0 for an offscreen context.
  uint32_t window_format() const;

  // The handles behind the context; defined in gl_context.cc, public only so that its helpers
  // there can fill one in.
  struct State;

 private:
  explicit GlContext(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

}  // namespace vt::render
