#include "render/gl_context.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <dlfcn.h>

#include <array>
#include <cstdint>
#include <mutex>
#include <stdexcept>
#include <utility>
#include <vector>

namespace vt::render {
namespace {

// OSMesa's ABI, declared here because libOSMesa is loaded at run time (dlopen) and osmesa.h
// drags in <GL/gl.h>, which clashes with <GL/glcorearb.h>. Values are those of GL/osmesa.h.
using OsMesaContextHandle = struct osmesa_context*;
using OsMesaCreateContextAttribsFn = OsMesaContextHandle (*)(const int* attribs,
                                                             OsMesaContextHandle share);
using OsMesaMakeCurrentFn = unsigned char (*)(OsMesaContextHandle, void* buffer, unsigned type,
                                              int width, int height);
using OsMesaDestroyContextFn = void (*)(OsMesaContextHandle);
using OsMesaGetProcAddressFn = GlProc (*)(const char* name);
constexpr int kOsMesaFormat = 0x22;
constexpr int kOsMesaRgba = 0x1908;  // GL_RGBA
constexpr int kOsMesaDepthBits = 0x30;
constexpr int kOsMesaStencilBits = 0x31;
constexpr int kOsMesaProfile = 0x33;
constexpr int kOsMesaCoreProfile = 0x34;
constexpr int kOsMesaContextMajorVersion = 0x36;
constexpr int kOsMesaContextMinorVersion = 0x37;
// OSMesa insists on a colour buffer for its default framebuffer; the renderer never draws into
// it (it has its own FBO), so a small one does.
constexpr int kOsMesaBufferSide = 4;

struct OsMesaLibrary {
  void* handle = nullptr;
  OsMesaCreateContextAttribsFn create_context_attribs = nullptr;
  OsMesaMakeCurrentFn make_current = nullptr;
  OsMesaDestroyContextFn destroy_context = nullptr;
  OsMesaGetProcAddressFn get_proc_address = nullptr;
};

// Loads libOSMesa once per process. It is never dlclose'd: Mesa's LLVM back end registers
// process-wide state that does not survive being unloaded.
Result<const OsMesaLibrary*> LoadOsMesa() {
  static std::mutex mutex;
  static OsMesaLibrary library;
  static std::string failure;
  const std::lock_guard<std::mutex> lock(mutex);
  if (library.handle != nullptr) return &library;
  if (!failure.empty()) return Error{"", 0, failure};
  for (const char* name : {"libOSMesa.so.8", "libOSMesa.so.6", "libOSMesa.so"}) {
    library.handle = dlopen(name, RTLD_NOW | RTLD_LOCAL);
    if (library.handle != nullptr) break;
  }
  if (library.handle == nullptr) {
    const char* why = dlerror();
    failure = std::string("dlopen(libOSMesa.so.8) failed: ") + (why ? why : "unknown error");
    return Error{"", 0, failure};
  }
  auto resolve = [](const char* symbol, auto* out) -> bool {
    *out = reinterpret_cast<std::remove_pointer_t<decltype(out)>>(dlsym(library.handle, symbol));
    if (*out == nullptr) failure = std::string("dlsym(") + symbol + ") failed in libOSMesa";
    return *out != nullptr;
  };
  if (!resolve("OSMesaCreateContextAttribs", &library.create_context_attribs) ||
      !resolve("OSMesaMakeCurrent", &library.make_current) ||
      !resolve("OSMesaDestroyContext", &library.destroy_context) ||
      !resolve("OSMesaGetProcAddress", &library.get_proc_address)) {
    library.handle = nullptr;
    return Error{"", 0, failure};
  }
  return &library;
}

// The OSMesa library for the loader below (set before LoadGlApi is called, under its mutex).
const OsMesaLibrary* g_osmesa = nullptr;

GlProc OsMesaProc(const char* name) { return g_osmesa->get_proc_address(name); }
GlProc EglProc(const char* name) { return reinterpret_cast<GlProc>(eglGetProcAddress(name)); }

std::string EglErrorName(EGLint error) {
  switch (error) {
    case EGL_SUCCESS:
      return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED:
      return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS:
      return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC:
      return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE:
      return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONTEXT:
      return "EGL_BAD_CONTEXT";
    case EGL_BAD_CONFIG:
      return "EGL_BAD_CONFIG";
    case EGL_BAD_CURRENT_SURFACE:
      return "EGL_BAD_CURRENT_SURFACE";
    case EGL_BAD_DISPLAY:
      return "EGL_BAD_DISPLAY";
    case EGL_BAD_SURFACE:
      return "EGL_BAD_SURFACE";
    case EGL_BAD_MATCH:
      return "EGL_BAD_MATCH";
    case EGL_BAD_PARAMETER:
      return "EGL_BAD_PARAMETER";
    case EGL_BAD_NATIVE_PIXMAP:
      return "EGL_BAD_NATIVE_PIXMAP";
    case EGL_BAD_NATIVE_WINDOW:
      return "EGL_BAD_NATIVE_WINDOW";
    case EGL_CONTEXT_LOST:
      return "EGL_CONTEXT_LOST";
    default:
      return "EGL error " + std::to_string(error);
  }
}

Error EglFailure(const std::string& call) {
  return Error{"", 0, call + " failed: " + EglErrorName(eglGetError())};
}

// EGL displays are per-process singletons (one per platform and native display), shared by
// every context on them, so a context never calls eglTerminate: the display stays initialised
// for the process's life. Terminating it would end the other contexts on it, and every
// re-initialisation reloads Mesa's DRI driver (whose unload also leaves its state leaked).
void AcquireDisplay(EGLDisplay) {}
void ReleaseDisplay(EGLDisplay) {}

}  // namespace

struct GlContext::State {
  GlBackend backend = GlBackend::kAuto;
  bool gles = false;
  GlApi gl;
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext egl_context = EGL_NO_CONTEXT;
  // A window context's surface, and whether the display is its own (a Wayland connection's):
  // Mesa finds a display by the native display's address, so one left initialised after its
  // connection closed would be handed to the next connection malloc places there.
  EGLSurface surface = EGL_NO_SURFACE;
  bool owns_display = false;
  uint32_t window_format = 0;  // the config's EGL_NATIVE_VISUAL_ID, for a window
  const OsMesaLibrary* osmesa = nullptr;
  OsMesaContextHandle osmesa_context = nullptr;
  std::vector<uint8_t> osmesa_buffer;

  ~State() {
    if (egl_context != EGL_NO_CONTEXT) {
      eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
      eglDestroyContext(display, egl_context);
    }
    if (surface != EGL_NO_SURFACE) eglDestroySurface(display, surface);
    if (display != EGL_NO_DISPLAY) {
      if (owns_display) {
        eglTerminate(display);
      } else {
        ReleaseDisplay(display);
      }
    }
    if (osmesa_context != nullptr) {
      osmesa->make_current(nullptr, nullptr, 0, 0, 0);
      osmesa->destroy_context(osmesa_context);
    }
  }
};

namespace {

// "XR24" for DRM_FORMAT_XRGB8888: a fourcc's four characters.
std::string FourccName(EGLint fourcc) {
  std::string name;
  for (int shift = 0; shift < 32; shift += 8) {
    const char c = static_cast<char>((static_cast<uint32_t>(fourcc) >> shift) & 0xff);
    name += (c >= ' ' && c <= '~') ? c : '?';
  }
  return name;
}

// The attributes every context's config asks for: 8-bit colour, 24-bit depth, the API's
// renderable bit; a window surface for a window, else a pbuffer (a config that offers it exists on
// both offscreen platforms; the context is then made current with no surface at all,
// EGL_KHR_surfaceless_context, and draws into its own FBO).
std::array<EGLint, 13> ConfigAttribs(bool gles, bool window) {
  return {EGL_SURFACE_TYPE,
          window ? EGL_WINDOW_BIT : EGL_PBUFFER_BIT,
          EGL_RENDERABLE_TYPE,
          gles ? EGL_OPENGL_ES3_BIT : EGL_OPENGL_BIT,
          EGL_RED_SIZE,
          8,
          EGL_GREEN_SIZE,
          8,
          EGL_BLUE_SIZE,
          8,
          EGL_DEPTH_SIZE,
          24,
          EGL_NONE};
}

// The first of `display`'s configs matching `attribs`. For a window: one whose native visual is
// `native_visual` when that is set (a GBM surface's buffers have one format, and Mesa lists its
// 10-bit configs first: "at least 8 bits" matches XR30 before XR24), else preferring one without
// alpha (an opaque XRGB buffer: the compositor blends nothing under the kiosk).
Result<EGLConfig> ChooseConfig(EGLDisplay display, const EGLint* attribs, bool opaque,
                               EGLint native_visual = 0) {
  constexpr EGLint kMaxConfigs = 64;
  std::array<EGLConfig, kMaxConfigs> configs{};
  EGLint count = 0;
  if (eglChooseConfig(display, attribs, configs.data(), opaque ? kMaxConfigs : 1, &count) !=
          EGL_TRUE ||
      count < 1) {
    return Error{"", 0, EglFailure("eglChooseConfig").reason + (count < 1 ? " (no config)" : "")};
  }
  if (native_visual != 0) {
    std::string found;
    for (EGLint i = 0; i < count; ++i) {
      EGLint visual = 0;
      if (eglGetConfigAttrib(display, configs[i], EGL_NATIVE_VISUAL_ID, &visual) != EGL_TRUE) {
        continue;
      }
      if (visual == native_visual) return configs[i];
      const std::string name = FourccName(visual);
      if (found.find(name) == std::string::npos) found += (found.empty() ? "" : ", ") + name;
    }
    return Error{"", 0,
                 "eglChooseConfig: no config of the window's format " + FourccName(native_visual) +
                     " (found " + (found.empty() ? "none" : found) + ")"};
  }
  for (EGLint i = 0; opaque && i < count; ++i) {
    EGLint alpha = -1;
    if (eglGetConfigAttrib(display, configs[i], EGL_ALPHA_SIZE, &alpha) == EGL_TRUE && alpha == 0) {
      return configs[i];
    }
  }
  return configs[0];
}

// A context on an initialised `display` (which `state` now co-owns), current, GL loaded: on a
// surface of `window` when it is set, else on no surface at all.
Status CreateEglContext(EGLDisplay display, GlProfile profile, const NativeWindow& window,
                        GlContext::State* state) {
  EGLint major = 0;
  EGLint minor = 0;
  if (eglInitialize(display, &major, &minor) != EGL_TRUE) return EglFailure("eglInitialize");
  if (!state->owns_display) AcquireDisplay(display);
  state->display = display;

  std::string failures;
  for (const bool gles : {false, true}) {
    if (gles && profile == GlProfile::kCore33) continue;
    if (!gles && profile == GlProfile::kGles3) continue;
    if (eglBindAPI(gles ? EGL_OPENGL_ES_API : EGL_OPENGL_API) != EGL_TRUE) {
      failures +=
          EglFailure(gles ? "eglBindAPI(EGL_OPENGL_ES_API)" : "eglBindAPI(EGL_OPENGL_API)").reason +
          "; ";
      continue;
    }
    const auto config_attribs = ConfigAttribs(gles, !window.empty());
    auto config = ChooseConfig(display, config_attribs.data(), !window.empty(),
                               static_cast<EGLint>(window.gbm_format));
    if (!config.ok()) {
      failures += config.error().reason + "; ";
      continue;
    }
    const std::array<EGLint, 7> core_attribs = {EGL_CONTEXT_MAJOR_VERSION,
                                                3,
                                                EGL_CONTEXT_MINOR_VERSION,
                                                3,
                                                EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                                EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                                EGL_NONE};
    const std::array<EGLint, 3> es_attribs = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_NONE};
    EGLContext context = eglCreateContext(display, *config, EGL_NO_CONTEXT,
                                          gles ? es_attribs.data() : core_attribs.data());
    if (context == EGL_NO_CONTEXT) {
      failures += EglFailure("eglCreateContext").reason + "; ";
      continue;
    }
    state->egl_context = context;
    if (!window.empty()) {
      void* native = window.is_gbm() ? window.gbm_surface : window.wayland_window;
      state->surface = eglCreatePlatformWindowSurface(display, *config, native, nullptr);
      if (state->surface == EGL_NO_SURFACE) return EglFailure("eglCreatePlatformWindowSurface");
      EGLint visual = 0;
      eglGetConfigAttrib(display, *config, EGL_NATIVE_VISUAL_ID, &visual);
      state->window_format = static_cast<uint32_t>(visual);
    }
    if (eglMakeCurrent(display, state->surface, state->surface, context) != EGL_TRUE) {
      return EglFailure(window.empty() ? "eglMakeCurrent (surfaceless)" : "eglMakeCurrent");
    }
    // The sink waits for the compositor's frame callbacks itself, with a time limit; Mesa's own
    // wait in eglSwapBuffers would block for good on a window that is not shown. (On GBM a swap
    // never waits: the sink's page flips pace the frames.)
    if (!window.empty() && !window.is_gbm() && eglSwapInterval(display, 0) != EGL_TRUE) {
      return EglFailure("eglSwapInterval(0)");
    }
    state->gles = gles;
    return LoadGlApi(&EglProc, &state->gl);
  }
  return Error{"", 0, failures.empty() ? "no GL profile was allowed" : failures};
}

Result<std::unique_ptr<GlContext::State>> CreateEglDevice(GlProfile profile) {
  auto query_devices =
      reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
  auto get_platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
      eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (query_devices == nullptr || get_platform_display == nullptr) {
    return Error{"", 0,
                 "eglGetProcAddress(eglQueryDevicesEXT) failed: no EGL_EXT_device_enumeration"};
  }
  constexpr EGLint kMaxDevices = 8;
  std::array<EGLDeviceEXT, kMaxDevices> devices{};
  EGLint device_count = 0;
  if (query_devices(kMaxDevices, devices.data(), &device_count) != EGL_TRUE) {
    return EglFailure("eglQueryDevicesEXT");
  }
  if (device_count == 0) return Error{"", 0, "eglQueryDevicesEXT found no EGL device"};
  std::string failures;
  for (EGLint i = 0; i < device_count; ++i) {
    EGLDisplay display = get_platform_display(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr);
    if (display == EGL_NO_DISPLAY) {
      failures += EglFailure("eglGetPlatformDisplayEXT(EGL_PLATFORM_DEVICE_EXT)").reason + "; ";
      continue;
    }
    auto state = std::make_unique<GlContext::State>();
    state->backend = GlBackend::kEglDevice;
    auto made = CreateEglContext(display, profile, NativeWindow{}, state.get());
    if (made.ok()) return state;
    failures += "device " + std::to_string(i) + ": " + made.error().reason + "; ";
  }
  return Error{"", 0, failures};
}

Result<std::unique_ptr<GlContext::State>> CreateEglSurfaceless(GlProfile profile) {
  EGLDisplay display =
      eglGetPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  if (display == EGL_NO_DISPLAY) {
    return EglFailure("eglGetPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA)");
  }
  auto state = std::make_unique<GlContext::State>();
  state->backend = GlBackend::kEglSurfaceless;
  auto made = CreateEglContext(display, profile, NativeWindow{}, state.get());
  if (!made.ok()) return made.error();
  return state;
}

// Keeps Mesa's DRI driver loaded for the process's life, as the offscreen displays do: a window
// context terminates its own display (above), and the last display of a driver unloads it, which
// leaks the driver's state (LeakSanitizer then reports it from an unknown module) and reloads it
// on the next window. One surfaceless display, initialised once, never terminated, no context.
void PinDriver() {
  static const bool pinned = [] {
    EGLDisplay display =
        eglGetPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    return display != EGL_NO_DISPLAY && eglInitialize(display, nullptr, nullptr) == EGL_TRUE;
  }();
  (void)pinned;  // without it the window still works; the driver is then reloaded per window
}

Result<std::unique_ptr<GlContext::State>> CreateEglWayland(GlProfile profile,
                                                           const NativeWindow& window) {
  if (window.empty()) {
    return Error{"", 0, "egl-wayland draws into a window, and only the wayland sink makes one"};
  }
  PinDriver();
  EGLDisplay display =
      eglGetPlatformDisplay(EGL_PLATFORM_WAYLAND_KHR, window.wayland_display, nullptr);
  if (display == EGL_NO_DISPLAY) {
    return EglFailure("eglGetPlatformDisplay(EGL_PLATFORM_WAYLAND_KHR)");
  }
  auto state = std::make_unique<GlContext::State>();
  state->backend = GlBackend::kEglWayland;
  state->owns_display = true;
  auto made = CreateEglContext(display, profile, window, state.get());
  if (!made.ok()) return made.error();
  return state;
}

Result<std::unique_ptr<GlContext::State>> CreateEglGbm(GlProfile profile,
                                                       const NativeWindow& window) {
  if (!window.is_gbm()) {
    return Error{"", 0, "egl-gbm draws into a GBM surface, and only the kms sink makes one"};
  }
  PinDriver();
  EGLDisplay display = eglGetPlatformDisplay(EGL_PLATFORM_GBM_KHR, window.gbm_device, nullptr);
  if (display == EGL_NO_DISPLAY) return EglFailure("eglGetPlatformDisplay(EGL_PLATFORM_GBM_KHR)");
  auto state = std::make_unique<GlContext::State>();
  state->backend = GlBackend::kEglGbm;
  // The device's own display, as a Wayland connection's is (above): ended with the context, and
  // by the sink before it destroys the device (TerminateGbmDisplay).
  state->owns_display = true;
  auto made = CreateEglContext(display, profile, window, state.get());
  if (!made.ok()) return made.error();
  return state;
}

Result<std::unique_ptr<GlContext::State>> CreateOsMesa(GlProfile profile) {
  if (profile == GlProfile::kGles3) return Error{"", 0, "OSMesa offers no OpenGL ES context"};
  auto library = LoadOsMesa();
  if (!library.ok()) return library.error();
  auto state = std::make_unique<GlContext::State>();
  state->backend = GlBackend::kOsMesa;
  state->osmesa = *library;
  const std::array<int, 13> attribs = {kOsMesaFormat,
                                       kOsMesaRgba,
                                       kOsMesaDepthBits,
                                       24,
                                       kOsMesaStencilBits,
                                       0,
                                       kOsMesaProfile,
                                       kOsMesaCoreProfile,
                                       kOsMesaContextMajorVersion,
                                       3,
                                       kOsMesaContextMinorVersion,
                                       3,
                                       0};
  state->osmesa_context = state->osmesa->create_context_attribs(attribs.data(), nullptr);
  if (state->osmesa_context == nullptr) {
    return Error{"", 0, "OSMesaCreateContextAttribs(OpenGL 3.3 core) failed"};
  }
  state->osmesa_buffer.assign(kOsMesaBufferSide * kOsMesaBufferSide * 4, 0);
  constexpr unsigned kGlUnsignedByte = 0x1401;
  if (state->osmesa->make_current(state->osmesa_context, state->osmesa_buffer.data(),
                                  kGlUnsignedByte, kOsMesaBufferSide, kOsMesaBufferSide) == 0) {
    return Error{"", 0, "OSMesaMakeCurrent failed"};
  }
  static std::mutex loader_mutex;
  const std::lock_guard<std::mutex> lock(loader_mutex);
  g_osmesa = state->osmesa;
  auto loaded = LoadGlApi(&OsMesaProc, &state->gl);
  if (!loaded.ok()) return loaded.error();
  return state;
}

Result<std::unique_ptr<GlContext::State>> CreateState(GlBackend backend, GlProfile profile,
                                                      const NativeWindow& window) {
  const GlBackend window_backend = window.is_gbm() ? GlBackend::kEglGbm : GlBackend::kEglWayland;
  if (!window.empty() && backend != GlBackend::kAuto && backend != window_backend) {
    return Error{"", 0,
                 std::string(window.is_gbm() ? "a GBM surface" : "a Wayland window") +
                     " is drawn into through " + std::string(GlBackendName(window_backend)) +
                     " only, not " + std::string(GlBackendName(backend))};
  }
  if (window.is_gbm() || backend == GlBackend::kEglGbm) return CreateEglGbm(profile, window);
  if (!window.empty() || backend == GlBackend::kEglWayland) {
    return CreateEglWayland(profile, window);
  }
  switch (backend) {
    case GlBackend::kEglDevice:
      return CreateEglDevice(profile);
    case GlBackend::kEglSurfaceless:
      return CreateEglSurfaceless(profile);
    case GlBackend::kOsMesa:
      return CreateOsMesa(profile);
    case GlBackend::kAuto:
    case GlBackend::kEglWayland:
    case GlBackend::kEglGbm:
      break;
  }
  std::string failures;
  for (const GlBackend each :
       {GlBackend::kEglDevice, GlBackend::kEglSurfaceless, GlBackend::kOsMesa}) {
    auto state = CreateState(each, profile, window);
    if (state.ok()) return state;
    failures += std::string(GlBackendName(each)) + ": " + state.error().reason +
                (each == GlBackend::kOsMesa ? "" : "; ");
  }
  return Error{"", 0, "no GL context could be made (" + failures + ")"};
}

}  // namespace

Status CheckGbmWindowSupport(void* gbm_device, uint32_t format) {
  EGLDisplay display = eglGetPlatformDisplay(EGL_PLATFORM_GBM_KHR, gbm_device, nullptr);
  if (display == EGL_NO_DISPLAY) return EglFailure("eglGetPlatformDisplay(EGL_PLATFORM_GBM_KHR)");
  if (eglInitialize(display, nullptr, nullptr) != EGL_TRUE) {
    return EglFailure("eglInitialize(EGL_PLATFORM_GBM_KHR)");
  }
  std::string failures;
  for (const bool gles : {false, true}) {
    const auto attribs = ConfigAttribs(gles, /*window=*/true);
    auto config =
        ChooseConfig(display, attribs.data(), /*opaque=*/true, static_cast<EGLint>(format));
    if (config.ok()) return {};
    failures += std::string(gles ? "OpenGL ES 3: " : "OpenGL: ") + config.error().reason +
                (gles ? "" : "; ");
  }
  eglTerminate(display);
  return Error{"", 0, failures};
}

void TerminateGbmDisplay(void* gbm_device) {
  EGLDisplay display = eglGetPlatformDisplay(EGL_PLATFORM_GBM_KHR, gbm_device, nullptr);
  if (display != EGL_NO_DISPLAY) eglTerminate(display);
}

Result<GlBackend> ParseGlBackend(std::string_view name) {
  for (const GlBackend each : {GlBackend::kAuto, GlBackend::kEglDevice, GlBackend::kEglSurfaceless,
                               GlBackend::kOsMesa, GlBackend::kEglWayland, GlBackend::kEglGbm}) {
    if (name == GlBackendName(each)) return each;
  }
  return Error{
      "", 0,
      "unknown GL back end '" + std::string(name) +
          "' (expected auto, egl-device, egl-surfaceless, osmesa, egl-wayland or egl-gbm)"};
}

GlContext::GlContext(std::unique_ptr<State> state) : state_(std::move(state)) {}
GlContext::GlContext(GlContext&& other) noexcept = default;
GlContext& GlContext::operator=(GlContext&& other) noexcept = default;
GlContext::~GlContext() = default;

Result<GlContext> GlContext::TryCreate(const GlContextOptions& options) {
  auto state = CreateState(options.backend, options.profile, options.window);
  if (!state.ok()) return state.error();
  return GlContext(std::move(state.value()));
}

GlContext GlContext::Create(const GlContextOptions& options) {
  auto context = TryCreate(options);
  if (!context.ok()) throw std::runtime_error("GL context: " + context.error().reason);
  return std::move(context.value());
}

GlBackend GlContext::backend() const { return state_->backend; }
bool GlContext::is_gles() const { return state_->gles; }
const GlApi& GlContext::gl() const { return state_->gl; }

std::string GlContext::description() const {
  const auto* renderer = reinterpret_cast<const char*>(state_->gl.GetString(GL_RENDERER));
  const auto* version = reinterpret_cast<const char*>(state_->gl.GetString(GL_VERSION));
  return std::string(renderer ? renderer : "?") + "; " + (version ? version : "?");
}

Status GlContext::MakeCurrent() const {
  if (state_->egl_context != EGL_NO_CONTEXT) {
    if (eglMakeCurrent(state_->display, state_->surface, state_->surface, state_->egl_context) !=
        EGL_TRUE) {
      return EglFailure("eglMakeCurrent");
    }
    return {};
  }
  constexpr unsigned kGlUnsignedByte = 0x1401;
  if (state_->osmesa->make_current(state_->osmesa_context, state_->osmesa_buffer.data(),
                                   kGlUnsignedByte, kOsMesaBufferSide, kOsMesaBufferSide) == 0) {
    return Error{"", 0, "OSMesaMakeCurrent failed"};
  }
  return {};
}

uint32_t GlContext::window_format() const { return state_->window_format; }

Status GlContext::SwapBuffers() const {
  if (state_->surface == EGL_NO_SURFACE) {
    return Error{"", 0, "eglSwapBuffers: the context has no window (it draws offscreen)"};
  }
  if (eglSwapBuffers(state_->display, state_->surface) != EGL_TRUE) {
    return EglFailure("eglSwapBuffers");
  }
  return {};
}

}  // namespace vt::render
