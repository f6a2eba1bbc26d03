#include "render/wayland_window.h"

#include <poll.h>
#include <sys/stat.h>
#include <wayland-client.h>
#include <wayland-egl.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <utility>

#include "base/c_handle.h"
#include "base/errno_text.h"
#include "base/monotonic_seconds.h"
#include "xdg-shell-client-protocol.h"

namespace vt::render {
namespace {

// How long Open waits for the globals and the first configure; a compositor that answers at all
// answers within milliseconds.
constexpr int kOpenTimeoutMs = 5000;
// The interface versions used: nothing newer than these is needed (set_fullscreen is in
// xdg_wm_base 1; wl_compositor 4 has damage_buffer).
constexpr uint32_t kCompositorVersion = 4;
constexpr uint32_t kWmBaseVersion = 1;

void DestroyEglWindow(wl_egl_window* window) { wl_egl_window_destroy(window); }

// Milliseconds left until `deadline_s` (MonotonicSeconds), >= 0.
int MillisecondsUntil(double deadline_s) {
  return std::max(0, static_cast<int>((deadline_s - MonotonicSeconds()) * 1000.0));
}

}  // namespace

struct WaylandWindow::State {
  std::string socket;
  int default_width = 0;
  int default_height = 0;
  // Declared in the order they are made: destroyed in reverse, the EGL window first and the
  // connection last.
  CHandle<wl_display, wl_display_disconnect> display;
  CHandle<wl_registry, wl_registry_destroy> registry;
  CHandle<wl_compositor, wl_compositor_destroy> compositor;
  CHandle<xdg_wm_base, xdg_wm_base_destroy> wm_base;
  CHandle<wl_surface, wl_surface_destroy> surface;
  CHandle<xdg_surface, xdg_surface_destroy> xdg;
  CHandle<xdg_toplevel, xdg_toplevel_destroy> toplevel;
  CHandle<wl_egl_window, DestroyEglWindow> egl_window;
  // The frame callback asked for and not come yet; null when none is outstanding.
  CHandle<wl_callback, wl_callback_destroy> frame_callback;

  // The size in use, and the one the newest configure asked for (0: the client's choice).
  int width = 0;
  int height = 0;
  int asked_width = 0;
  int asked_height = 0;
  // A configure that is not acknowledged yet, and its serial.
  bool configure_pending = false;
  uint32_t configure_serial = 0;
  bool close_requested = false;

  Error Fail(const std::string& why) const { return Error{socket, 0, why}; }

  // The connection's fatal error, named: a protocol error's interface and code, or errno's text.
  Error Broken(const char* call) const {
    const int code = wl_display_get_error(display.get());
    std::string why;
    if (code == EPROTO) {
      const wl_interface* interface = nullptr;
      uint32_t id = 0;
      const uint32_t protocol_error = wl_display_get_protocol_error(display.get(), &interface, &id);
      why = "protocol error " + std::to_string(protocol_error) + " on " +
            (interface != nullptr ? interface->name : "?") + "@" + std::to_string(id);
    } else {
      why = ErrnoText(code != 0 ? code : errno);
    }
    return Fail("the connection to the compositor failed (" + std::string(call) + ": " + why + ")");
  }

  // Reads and dispatches the events that arrive within `timeout_ms` (0: only those there now),
  // after sending what is queued. The pattern of wl_display_prepare_read, so that Mesa's own
  // event queue on the same connection is served too.
  Status Pump(int timeout_ms) {
    wl_display* d = display.get();
    while (wl_display_prepare_read(d) != 0) {
      if (wl_display_dispatch_pending(d) < 0) return Broken("wl_display_dispatch_pending");
    }
    // A full socket (EAGAIN) is sent on the next pump; anything else is a broken connection.
    if (wl_display_flush(d) < 0 && errno != EAGAIN) {
      wl_display_cancel_read(d);
      return Broken("wl_display_flush");
    }
    pollfd poll_fd{wl_display_get_fd(d), POLLIN, 0};
    const int ready = poll(&poll_fd, 1, timeout_ms);
    if (ready <= 0) {
      const int poll_errno = errno;
      wl_display_cancel_read(d);
      if (ready < 0 && poll_errno != EINTR) {
        return Fail("poll on the compositor's socket failed: " + ErrnoText(poll_errno));
      }
    } else if (wl_display_read_events(d) < 0) {
      return Broken("wl_display_read_events");
    }
    if (wl_display_dispatch_pending(d) < 0) return Broken("wl_display_dispatch_pending");
    return {};
  }

  // Pumps until `done()` or `timeout_ms` passed; false on time-out.
  template <typename Done>
  Result<bool> PumpUntil(Done done, int timeout_ms) {
    const double deadline_s = MonotonicSeconds() + timeout_ms / 1000.0;
    while (!done()) {
      const int left_ms = MillisecondsUntil(deadline_s);
      if (left_ms == 0) return false;
      auto pumped = Pump(left_ms);
      if (!pumped.ok()) return pumped.error();
    }
    return true;
  }

  // Takes the newest configure: the size (the options' for 0), the EGL window resized to it
  // (applied by the next swap) and the configure acknowledged before that swap commits.
  void ApplyConfigure() {
    if (!configure_pending) return;
    configure_pending = false;
    const int w = asked_width > 0 ? asked_width : default_width;
    const int h = asked_height > 0 ? asked_height : default_height;
    if (w != width || h != height) {
      width = w;
      height = h;
      if (egl_window) wl_egl_window_resize(egl_window.get(), width, height, 0, 0);
    }
    xdg_surface_ack_configure(xdg.get(), configure_serial);
  }

  // The listeners: each event's handler, `data` being this State.
  static void OnGlobal(void* data, wl_registry* registry, uint32_t name, const char* interface,
                       uint32_t version) {
    auto* state = static_cast<State*>(data);
    if (std::strcmp(interface, wl_compositor_interface.name) == 0 && !state->compositor) {
      state->compositor.reset(static_cast<wl_compositor*>(wl_registry_bind(
          registry, name, &wl_compositor_interface, std::min(version, kCompositorVersion))));
    } else if (std::strcmp(interface, xdg_wm_base_interface.name) == 0 && !state->wm_base) {
      state->wm_base.reset(static_cast<xdg_wm_base*>(wl_registry_bind(
          registry, name, &xdg_wm_base_interface, std::min(version, kWmBaseVersion))));
    }
  }
  static void OnGlobalRemove(void*, wl_registry*, uint32_t) {}
  static void OnPing(void*, xdg_wm_base* wm_base, uint32_t serial) {
    xdg_wm_base_pong(wm_base, serial);
  }
  static void OnSurfaceConfigure(void* data, xdg_surface*, uint32_t serial) {
    auto* state = static_cast<State*>(data);
    state->configure_pending = true;
    state->configure_serial = serial;
  }
  static void OnToplevelConfigure(void* data, xdg_toplevel*, int32_t width, int32_t height,
                                  wl_array*) {
    auto* state = static_cast<State*>(data);
    state->asked_width = width;
    state->asked_height = height;
  }
  static void OnClose(void* data, xdg_toplevel*) {
    static_cast<State*>(data)->close_requested = true;
  }
  static void OnConfigureBounds(void*, xdg_toplevel*, int32_t, int32_t) {}
  static void OnWmCapabilities(void*, xdg_toplevel*, wl_array*) {}
  static void OnFrameDone(void* data, wl_callback*, uint32_t) {
    static_cast<State*>(data)->frame_callback.reset();
  }

  static constexpr wl_registry_listener kRegistryListener = {&OnGlobal, &OnGlobalRemove};
  static constexpr xdg_wm_base_listener kWmBaseListener = {&OnPing};
  static constexpr xdg_surface_listener kSurfaceListener = {&OnSurfaceConfigure};
  static constexpr xdg_toplevel_listener kToplevelListener = {
      &OnToplevelConfigure, &OnClose, &OnConfigureBounds, &OnWmCapabilities};
  static constexpr wl_callback_listener kFrameListener = {&OnFrameDone};
};

namespace {

// Where $WAYLAND_DISPLAY points, or why no compositor can be there.
Result<std::string> CompositorSocket() {
  const char* name = std::getenv("WAYLAND_DISPLAY");
  if (name == nullptr || *name == '\0') {
    return Error{"", 0, "WAYLAND_DISPLAY is not set: no compositor to draw on"};
  }
  if (name[0] == '/') return std::string(name);
  const char* runtime_dir = std::getenv("XDG_RUNTIME_DIR");
  if (runtime_dir == nullptr || *runtime_dir == '\0') {
    return Error{
        "", 0,
        std::string("XDG_RUNTIME_DIR is not set, so WAYLAND_DISPLAY=") + name + " names no socket"};
  }
  return std::string(runtime_dir) + "/" + name;
}

}  // namespace

Result<std::unique_ptr<WaylandWindow>> WaylandWindow::Open(const WaylandWindowOptions& options,
                                                           bool* no_compositor) {
  if (no_compositor != nullptr) *no_compositor = true;
  auto state = std::make_unique<State>();
  state->default_width = std::max(1, options.width);
  state->default_height = std::max(1, options.height);
  state->width = state->default_width;
  state->height = state->default_height;
  // WAYLAND_SOCKET (a descriptor handed over by the compositor) wins over WAYLAND_DISPLAY, as in
  // wl_display_connect itself.
  const char* handed_socket = std::getenv("WAYLAND_SOCKET");
  if (handed_socket != nullptr && *handed_socket != '\0') {
    state->socket = std::string("WAYLAND_SOCKET=") + handed_socket;
  } else {
    auto socket = CompositorSocket();
    if (!socket.ok()) return socket.error();
    state->socket = *socket;
    struct stat info {};
    if (stat(state->socket.c_str(), &info) != 0) {
      return state->Fail("no compositor: the socket is missing (" + ErrnoText() + ")");
    }
  }
  state->display.reset(wl_display_connect(nullptr));
  if (!state->display) {
    return state->Fail("cannot connect to the compositor: " + ErrnoText());
  }
  if (no_compositor != nullptr) *no_compositor = false;

  state->registry.reset(wl_display_get_registry(state->display.get()));
  wl_registry_add_listener(state->registry.get(), &State::kRegistryListener, state.get());
  // The globals: the registry's first burst, ended by a sync's callback.
  bool synced = false;
  CHandle<wl_callback, wl_callback_destroy> sync(wl_display_sync(state->display.get()));
  static constexpr wl_callback_listener kSyncListener = {
      [](void* data, wl_callback*, uint32_t) { *static_cast<bool*>(data) = true; }};
  wl_callback_add_listener(sync.get(), &kSyncListener, &synced);
  auto globals = state->PumpUntil([&] { return synced; }, kOpenTimeoutMs);
  if (!globals.ok()) return globals.error();
  if (!*globals) return state->Fail("the compositor sent no globals within 5 s");
  sync.reset();
  if (!state->compositor) return state->Fail("the compositor has no wl_compositor");
  if (!state->wm_base) {
    return state->Fail("the compositor has no xdg_wm_base (xdg-shell), so no window can be made");
  }
  xdg_wm_base_add_listener(state->wm_base.get(), &State::kWmBaseListener, state.get());

  state->surface.reset(wl_compositor_create_surface(state->compositor.get()));
  state->xdg.reset(xdg_wm_base_get_xdg_surface(state->wm_base.get(), state->surface.get()));
  xdg_surface_add_listener(state->xdg.get(), &State::kSurfaceListener, state.get());
  state->toplevel.reset(xdg_surface_get_toplevel(state->xdg.get()));
  xdg_toplevel_add_listener(state->toplevel.get(), &State::kToplevelListener, state.get());
  xdg_toplevel_set_title(state->toplevel.get(), options.title.c_str());
  xdg_toplevel_set_app_id(state->toplevel.get(), options.app_id.c_str());
  xdg_toplevel_set_fullscreen(state->toplevel.get(), nullptr);
  // The first commit carries no buffer: it asks for the first configure, which must be
  // acknowledged before a buffer may be attached.
  wl_surface_commit(state->surface.get());
  auto configured = state->PumpUntil([&] { return state->configure_pending; }, kOpenTimeoutMs);
  if (!configured.ok()) return configured.error();
  if (!*configured) return state->Fail("the compositor sent no configure within 5 s");
  state->ApplyConfigure();
  state->egl_window.reset(wl_egl_window_create(state->surface.get(), state->width, state->height));
  if (!state->egl_window) return state->Fail("wl_egl_window_create failed");
  return std::unique_ptr<WaylandWindow>(new WaylandWindow(std::move(state)));
}

WaylandWindow::WaylandWindow(std::unique_ptr<State> state) : state_(std::move(state)) {}
WaylandWindow::~WaylandWindow() = default;

NativeWindow WaylandWindow::native() const {
  return NativeWindow{state_->display.get(), state_->egl_window.get()};
}
const std::string& WaylandWindow::socket() const { return state_->socket; }
int WaylandWindow::width() const { return state_->width; }
int WaylandWindow::height() const { return state_->height; }
bool WaylandWindow::close_requested() const { return state_->close_requested; }

Status WaylandWindow::HandleEvents() {
  auto pumped = state_->Pump(0);
  if (!pumped.ok()) return pumped;
  state_->ApplyConfigure();
  return {};
}

void WaylandWindow::RequestFrameCallback() {
  if (state_->frame_callback) return;
  state_->frame_callback.reset(wl_surface_frame(state_->surface.get()));
  wl_callback_add_listener(state_->frame_callback.get(), &State::kFrameListener, state_.get());
}

bool WaylandWindow::frame_callback_pending() const { return state_->frame_callback != nullptr; }

Result<bool> WaylandWindow::WaitForFrameCallback(int timeout_ms) {
  return state_->PumpUntil([&] { return !state_->frame_callback; }, timeout_ms);
}

void WaylandWindow::Unmap() {
  wl_surface_attach(state_->surface.get(), nullptr, 0, 0);
  wl_surface_commit(state_->surface.get());
  wl_display_flush(state_->display.get());
}

}  // namespace vt::render
