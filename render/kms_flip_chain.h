// Which of a page-flipped display's buffers the screen shows and which one a queued flip will
// show, so that a buffer goes back to be drawn into only once the screen has left it (drawing
// into the buffer being scanned out tears; handing back the one a flip waits for corrupts the
// next frame). At most one flip is in flight, so frames are paced by the display's vertical
// blank, as in kmscube's legacy back end.
//
// Pure bookkeeping over the caller's buffers (a gbm_bo, a dumb buffer): no DRM call, so it is
// tested without a card (tests/render/kms_sink_test.cc). It owns no buffer.
#pragma once

namespace vt::render {

template <typename Buffer>
class FlipChain {
 public:
  // The buffer on the screen (null before the first is shown), and the one a queued flip will
  // show (null when no flip is in flight).
  Buffer* front() const { return front_; }
  Buffer* pending() const { return pending_; }
  bool flip_pending() const { return pending_ != nullptr; }
  // Nothing is on the screen yet: the next buffer is shown by a mode set (drmModeSetCrtc), the
  // ones after by page flips.
  bool needs_mode_set() const { return front_ == nullptr && pending_ == nullptr; }

  // `buffer` (non-null) is on the screen now: a mode set takes effect before it returns. The
  // buffer it replaced, to hand back, goes to `*replaced` when given (null when none). False, and
  // nothing changes, when a flip is in flight (it would land after and hide `buffer`).
  bool Shown(Buffer* buffer, Buffer** replaced = nullptr) {
    if (buffer == nullptr || pending_ != nullptr) return false;
    if (replaced != nullptr) *replaced = front_;
    front_ = buffer;
    return true;
  }
  // A flip to `buffer` (non-null) was queued. False, and nothing changes, when one is already in
  // flight or nothing is on the screen yet (the first buffer needs the mode set).
  bool Queued(Buffer* buffer) {
    if (buffer == nullptr || pending_ != nullptr || front_ == nullptr) return false;
    pending_ = buffer;
    return true;
  }
  // The queued flip completed (its event came): the pending buffer is on the screen. Returns the
  // one it replaced, to hand back; null when no flip was in flight.
  Buffer* Flipped() {
    if (pending_ == nullptr) return nullptr;
    Buffer* replaced = front_;
    front_ = pending_;
    pending_ = nullptr;
    return replaced;
  }

 private:
  Buffer* front_ = nullptr;
  Buffer* pending_ = nullptr;
};

}  // namespace vt::render
