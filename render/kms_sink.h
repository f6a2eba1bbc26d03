// The kiosk display with no display server: frames shown on a monitor through DRM/KMS
// (libdrm), vblank-paced page flips so a frame never tears.
//
// The renderer draws straight into the card's scanout buffers: a GBM surface of the mode's size
// that its EGL context is made on (window(), back end egl-gbm; render/kms_gbm_surface.h), as
// kmscube and wlroots' DRM back end do. Each Present draws the scene (scaled to fit, its aspect
// kept: render/letterbox.h), swaps, locks the drawn buffer and flips to it; no read-back. At most
// one flip is in flight: a frame first waits (up to kFlipTimeoutMs) for the flip before it, and
// only then hands the buffer the screen left back to be drawn into (render/kms_flip_chain.h).
//
// When GBM or EGL on GBM is not there on the card (a driver without EGL GBM support), or the
// configuration chose an offscreen GL back end (KmsOptions::draw_through_gbm), it falls back to
// two dumb buffers that read-back frames are copied into (Show; centred, no scaling;
// render/kms_dumb_buffers.h), saying so once on stderr when it was not chosen.
//
// Needs a DRM card the process may open (the service's group `video`) and DRM master (no
// compositor on the card). A display that stops answering (a flip not done in kFlipTimeoutMs, a
// flip refused because another process took the card) fails the one frame that notices, saying
// so, and every later frame is dropped at once: no crash, no busy loop. Closing gives the
// console's CRTC back.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "render/frame_sink.h"
#include "render/kms_card.h"

namespace vt::render {

class KmsSink final : public FrameSink {
 public:
  // Opens the card (render/kms_card.h: the error names the device and what failed, e.g.
  // "/dev/dri/card1: cannot open the DRM device: No such file or directory", "/dev/null: not a
  // KMS device (...)", "...: busy: DRM master is held by another process ..."), then makes the
  // GBM surface, else the dumb buffers (shown black at once).
  static Result<std::unique_ptr<KmsSink>> TryOpen(const KmsOptions& options = {});
  // As TryOpen, throwing std::runtime_error (for start-up).
  static std::unique_ptr<KmsSink> Open(const KmsOptions& options = {});

  // Gives the console's CRTC back. On GBM, the renderer's context made on window() must be gone.
  ~KmsSink() override;
  KmsSink(const KmsSink&) = delete;
  KmsSink& operator=(const KmsSink&) = delete;

  // GBM: draws `scene` with `renderer` (made on window()) into the next scanout buffer at the
  // mode's size and flips to it; the first frame sets the mode. Returns once the flip is queued,
  // before the screen shows it. `image` is not used. Dumb buffers: the frame is read back into
  // `image` and handed to Show.
  Status Present(Renderer& renderer, const Scene& scene, Image* image, int64_t index) override;
  // Dumb buffers: copies `frame` into the buffer not on the screen and flips to it (waiting for
  // the previous flip first). GBM: frames come through Present only; fails saying so.
  Status Show(const Image& frame, int64_t index) override;
  // The GBM surface, or none on the dumb-buffer path (the renderer then draws offscreen).
  NativeWindow window() const override;
  std::string_view name() const override { return "kms"; }

  // The display mode in use, pixels.
  int mode_width() const;
  int mode_height() const;
  // True when frames are drawn into GBM buffers, false on the dumb-buffer path.
  bool draws_through_gbm() const;
  // "/dev/dri/card0 1920x1080, GBM scanout buffers" or "..., dumb buffers", for the log.
  std::string Describe() const;
  // True once the display stopped answering: frames are dropped from then on.
  bool stopped() const { return stopped_; }

  // The card, its buffers and the flips in flight; defined in kms_sink.cc.
  struct State;

 private:
  explicit KmsSink(std::unique_ptr<State> state);
  // Stops drawing for good; the error says why, once.
  Error Stop(const Error& why);
  // Waits for the flip in flight, if any, and hands back the buffer the screen left.
  Status FinishFlip();

  std::unique_ptr<State> state_;
  bool stopped_ = false;
};

}  // namespace vt::render
