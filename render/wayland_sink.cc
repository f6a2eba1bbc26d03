#include "render/wayland_sink.h"

#include <utility>

namespace vt::render {

Result<std::unique_ptr<WaylandSink>> WaylandSink::TryOpen(const WaylandOptions& options,
                                                          bool* no_compositor) {
  WaylandWindowOptions window_options;
  window_options.width = options.width;
  window_options.height = options.height;
  auto window = WaylandWindow::Open(window_options, no_compositor);
  if (!window.ok()) return window.error();
  return std::unique_ptr<WaylandSink>(new WaylandSink(std::move(*window)));
}

Error WaylandSink::Stop(const Error& why) {
  stopped_ = true;
  return Error{why.file, why.line, why.reason + "; no more frames are drawn"};
}

Status WaylandSink::Present(Renderer& renderer, const Scene& scene, Image*, int64_t) {
  if (stopped_) return {};
  // One frame in flight: the one before must have been shown (its frame callback came) before
  // this one is drawn. The wait overlaps the compositor's work with the wait for the next scene,
  // so it is mostly over before it starts.
  if (window_->frame_callback_pending()) {
    auto shown = window_->WaitForFrameCallback(kFrameCallbackTimeoutMs);
    if (!shown.ok()) return Stop(shown.error());
    ++(*shown ? frames_paced_ : frames_unpaced_);
  }
  auto events = window_->HandleEvents();  // after the wait: the newest configure
  if (!events.ok()) return Stop(events.error());
  if (window_->close_requested()) {
    window_->Unmap();
    return Stop(Error{window_->socket(), 0, "the compositor closed the kiosk window"});
  }
  // Asked for before the swap, so that the swap's commit carries it.
  window_->RequestFrameCallback();
  auto drawn = renderer.DrawToWindow(scene, window_->width(), window_->height());
  if (!drawn.ok()) {
    // A swap fails when the connection broke under it: say that, not EGL's word for it.
    auto broken = window_->HandleEvents();
    if (!broken.ok()) return Stop(broken.error());
    return drawn;
  }
  return {};
}

Status WaylandSink::Show(const Image&, int64_t) {
  return Error{window_->socket(), 0,
               "the wayland sink draws through its window (Present), not from images"};
}

}  // namespace vt::render
