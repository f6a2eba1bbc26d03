// The kiosk display under a Wayland compositor (cage, systemd/vtherapist-kiosk.service): the
// daemon as a Wayland client with one fullscreen xdg-shell window. The renderer draws straight
// into it through EGL on the compositor's display (libwayland-egl; no read-back: FrameSink's
// Present), and frames are paced by the compositor's frame callbacks.
//
// The window takes the compositor's size (the output's); a frame of another size is scaled to
// fit, its aspect kept (render/letterbox.h). When the compositor goes away or closes the window,
// the one frame that notices fails saying so, and every later frame is dropped at once: one log
// line, no crash, no busy loop, and the session goes on without a screen.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "render/frame_sink.h"
#include "render/render_options.h"
#include "render/wayland_window.h"

namespace vt::render {

// How long a frame waits for the compositor to have shown the one before, milliseconds: a
// 60 Hz output answers within 17 ms of a commit; a window that is not shown (an output turned
// off) gets no callback at all, and is then drawn at most this often.
inline constexpr int kFrameCallbackTimeoutMs = 100;

struct WaylandOptions {
  // The window's size until the compositor chooses one, pixels, >= 1.
  int width = kKioskWidth;
  int height = kKioskHeight;
};

class WaylandSink final : public FrameSink {
 public:
  // Connects and makes the window (render/wayland_window.h: the error names the socket and what
  // failed; `*no_compositor` tells a compositor that is not there from one that failed).
  static Result<std::unique_ptr<WaylandSink>> TryOpen(const WaylandOptions& options = {},
                                                      bool* no_compositor = nullptr);

  // Draws `scene` into the window with `renderer` (made on window()) at the size of the
  // compositor's newest configure, once the frame before was shown: it waits up to
  // kFrameCallbackTimeoutMs for that frame's callback, then draws anyway. Returns once the frame
  // is committed, before the compositor has shown it. `image` is not used.
  Status Present(Renderer& renderer, const Scene& scene, Image* image, int64_t index) override;
  // Frames come through Present only: fails saying so.
  Status Show(const Image& frame, int64_t index) override;
  NativeWindow window() const override { return window_->native(); }
  std::string_view name() const override { return "wayland"; }

  // The window's size now, pixels.
  int width() const { return window_->width(); }
  int height() const { return window_->height(); }
  const std::string& socket() const { return window_->socket(); }
  // Frames whose predecessor the compositor had shown within kFrameCallbackTimeoutMs, and those
  // drawn after the time-out.
  int64_t frames_paced() const { return frames_paced_; }
  int64_t frames_unpaced() const { return frames_unpaced_; }
  // True once the connection broke or the window was closed: frames are dropped from then on.
  bool stopped() const { return stopped_; }

 private:
  explicit WaylandSink(std::unique_ptr<WaylandWindow> window) : window_(std::move(window)) {}
  // Stops drawing for good; the error says why, once.
  Error Stop(const Error& why);

  std::unique_ptr<WaylandWindow> window_;
  bool stopped_ = false;
  int64_t frames_paced_ = 0;
  int64_t frames_unpaced_ = 0;
};

}  // namespace vt::render
