// One DRM card driven through KMS for the kiosk display (libdrm's legacy mode-setting API, as
// kmscube's legacy back end): the card opened and checked, a connected connector with its mode
// and CRTC, DRM master held, the CRTC the console had saved and given back on close, and the
// mode set and page flips of framebuffers that the sink's buffers (GBM or dumb) are wrapped in.
//
// Every error names the device and the call that failed. Used by one thread at a time (opened on
// one, handed to the display's thread).
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "base/result.h"

namespace vt::render {

// How long a frame waits for the flip before it, milliseconds: a 60 Hz display flips within
// 17 ms, a 24 Hz one within 42; a flip not done in 100 ms means the display is gone.
inline constexpr int kFlipTimeoutMs = 100;

struct KmsOptions {
  // The DRM card, or empty for the first of /dev/dri/card0..card7 that has a connected output.
  std::string device;
  // Preferred mode size; the connector's preferred mode when none matches.
  int width = 1280;
  int height = 720;
  // Draw through GBM and EGL into scanout buffers (render/kms_sink.h); false: the frames come
  // as images, copied into dumb buffers (an offscreen GL back end chosen in [render]).
  bool draw_through_gbm = true;
};

// drmModeAddFB2 for a buffer of one plane: `handle` (its GEM handle on card `fd`), `pitch` bytes
// a row, `width` x `height` pixels of DRM fourcc `format`. 0 with `*fb` set, else the errno. The
// card's dumb buffers and the GBM surface's buffer objects are both shown through it.
int AddOnePlaneFramebuffer(int fd, uint32_t width, uint32_t height, uint32_t format,
                           uint32_t handle, uint32_t pitch, uint32_t* fb);

class KmsCard {
 public:
  // Opens `options.device` (or scans card0..card7), checks it is a KMS device, picks a connected
  // output and takes DRM master. Errors: "cannot open the DRM device: No such file or
  // directory", "not a KMS device (drmGetVersion failed: ...)", "no connected output with a
  // mode", "busy: DRM master is held by another process ...", each after the device's path.
  static Result<std::unique_ptr<KmsCard>> Open(const KmsOptions& options);
  // RestoreConsole, then closes. Framebuffers made on the card must be removed before (their
  // owners do it through `fd()`).
  ~KmsCard();
  KmsCard(const KmsCard&) = delete;
  KmsCard& operator=(const KmsCard&) = delete;

  int fd() const;
  // "/dev/dri/card0".
  const std::string& device() const;
  // The mode in use, pixels.
  int mode_width() const;
  int mode_height() const;
  // An error naming the device: "<device>: <what>".
  Error Fail(const std::string& what) const;

  // Wraps a buffer object of the mode's size in an XRGB8888 framebuffer (drmModeAddFB2);
  // `handle` is the buffer's GEM handle on this card, `pitch` its bytes per row.
  Result<uint32_t> AddFramebuffer(uint32_t handle, uint32_t pitch) const;
  // Shows framebuffer `fb` by a mode set (the first frame): done when it returns.
  Status SetMode(uint32_t fb);
  // Queues a flip to `fb` on the next vertical blank, with an event; fails when one is already
  // in flight. EBUSY/EACCES are reported as the display being taken (busy).
  Status QueueFlip(uint32_t fb);
  bool flip_pending() const;
  // Waits up to `timeout_ms` in all for the queued flip's event (poll + drmHandleEvent). True
  // when it came (or none was in flight), false on time-out (the flip is still in flight); fails
  // when poll or drmHandleEvent does.
  Result<bool> WaitForFlip(int timeout_ms);
  // Waits (bounded) for a flip in flight and gives the saved CRTC back (the console), so a
  // stopped service leaves no frozen frame; once. Called before the framebuffers shown are
  // removed, the screen goes from the last frame to the console without a black one.
  void RestoreConsole();

  // The card's handles; defined in kms_card.cc.
  struct State;

 private:
  explicit KmsCard(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

}  // namespace vt::render
