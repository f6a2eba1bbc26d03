// The kiosk's window on a Wayland compositor (cage, the kiosk session's): the connection, a
// surface with an xdg-shell toplevel that asks to be fullscreen, and the wl_egl_window that an
// EGL surface is made on (render/gl_context.h). It follows what the compositor says: configure
// (the window's size), close, ping, and the frame callbacks that pace frames.
//
// Every wait has a time limit and a broken connection is an error, never a wait, so a
// compositor that hangs or goes away cannot stall or spin the thread that draws. Used by one
// thread at a time (it may be opened on one and handed to another).
#pragma once

#include <memory>
#include <string>

#include "base/result.h"
#include "render/gl_context.h"

namespace vt::render {

struct WaylandWindowOptions {
  // The size until the compositor chooses one (a configure of 0 x 0 leaves it to the client),
  // pixels, >= 1.
  int width = 1280;
  int height = 720;
  // xdg_toplevel's title and application id.
  std::string title = "vtherapist";
  std::string app_id = "vtherapist";
};

class WaylandWindow {
 public:
  // Connects to the compositor named by $WAYLAND_DISPLAY (a socket name in $XDG_RUNTIME_DIR, or
  // an absolute path; or the descriptor in $WAYLAND_SOCKET), makes the toplevel and waits up to
  // 5 s for its first configure. The error names the socket and the call that failed.
  // `*no_compositor`, when given, tells whether the failure was that no compositor answers
  // (WAYLAND_DISPLAY unset, its socket missing or refusing), as opposed to one that answers
  // wrongly (no xdg_wm_base, no configure).
  static Result<std::unique_ptr<WaylandWindow>> Open(const WaylandWindowOptions& options,
                                                     bool* no_compositor = nullptr);
  // Destroys the window and closes the connection: any EGL surface made on it must be gone.
  ~WaylandWindow();
  WaylandWindow(const WaylandWindow&) = delete;
  WaylandWindow& operator=(const WaylandWindow&) = delete;

  // The handles for GlContextOptions::window.
  NativeWindow native() const;
  // The socket connected to, for the log ("/run/user/1001/wayland-0").
  const std::string& socket() const;

  // Dispatches what the compositor has sent, without waiting, and applies the newest configure
  // (resizes the EGL window, acknowledges it): call before drawing a frame. Fails when the
  // connection is broken.
  Status HandleEvents();
  // The window's size, pixels (>= 1): the compositor's (the output's, for a fullscreen window),
  // else the options'.
  int width() const;
  int height() const;
  // The compositor asked the window to close (xdg_toplevel.close).
  bool close_requested() const;

  // Asks for a frame callback with the next commit, unless one is still outstanding (a window
  // that is not shown gets none, and they would pile up).
  void RequestFrameCallback();
  // A frame callback was asked for and has not come yet.
  bool frame_callback_pending() const;
  // Sends what is queued and waits up to `timeout_ms` for the outstanding frame callback. True
  // when it came (the compositor showed the frame and wants the next) or none is outstanding,
  // false on time-out; fails when the connection is broken.
  Result<bool> WaitForFrameCallback(int timeout_ms);
  // Takes the window off the screen (a null buffer committed); best effort.
  void Unmap();

  // The connection's objects; defined in wayland_window.cc.
  struct State;

 private:
  explicit WaylandWindow(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

}  // namespace vt::render
