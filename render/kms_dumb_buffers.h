// The KMS sink's fallback buffers, for a card whose driver has no EGL GBM support or a [render]
// back end that draws offscreen: two DRM dumb buffers of the mode's size, mapped, each wrapped in
// an XRGB8888 framebuffer, that a read-back frame is copied into (centred: cropped or
// letter-boxed when the sizes differ; no scaling) before it is flipped to.
#pragma once

#include <array>
#include <cstdint>
#include <memory>

#include "base/result.h"
#include "render/image.h"
#include "render/kms_card.h"

namespace vt::render {

// One dumb buffer: its GEM handle, bytes per row, size, framebuffer and mapping.
struct DumbBuffer {
  uint32_t handle = 0;
  uint32_t pitch = 0;
  uint64_t size = 0;
  uint32_t fb = 0;
  uint8_t* pixels = nullptr;
};

class KmsDumbBuffers {
 public:
  // Makes both buffers on `card` (which must outlive them), cleared to black. The error names
  // the device and the call (DRM_IOCTL_MODE_CREATE_DUMB, drmModeAddFB2, ..._MAP_DUMB, mmap).
  static Result<std::unique_ptr<KmsDumbBuffers>> Create(const KmsCard& card);
  // Unmaps and removes both (their framebuffers first).
  ~KmsDumbBuffers();
  KmsDumbBuffers(const KmsDumbBuffers&) = delete;
  KmsDumbBuffers& operator=(const KmsDumbBuffers&) = delete;

  // Buffer 0 or 1.
  DumbBuffer* buffer(int index) { return &buffers_[index]; }
  // The other one of the two.
  DumbBuffer* other(const DumbBuffer* buffer) {
    return buffer == &buffers_[0] ? &buffers_[1] : &buffers_[0];
  }
  // Copies `frame` (RGBA) into `buffer` as XRGB8888, centred in the mode.
  void Copy(const Image& frame, DumbBuffer* buffer) const;

 private:
  explicit KmsDumbBuffers(const KmsCard& card) : card_(card) {}

  const KmsCard& card_;
  std::array<DumbBuffer, 2> buffers_{};
};

}  // namespace vt::render
