// The KMS sink's scanout buffers, drawn into by EGL with no read-back (the way kmscube and
// wlroots' DRM back end do it): a GBM device on the card, a gbm_surface of the mode's size in
// XRGB8888 for scanout and rendering, which the renderer's EGL context is made on
// (NativeWindow, back end egl-gbm), and the DRM framebuffer of each of its buffer objects, made
// the first time the bo is locked and kept in its user data, so it is removed with the bo.
//
// Each swap makes the drawn bo the surface's front; the sink locks it, flips to its framebuffer
// and releases it once the screen has left it (render/kms_flip_chain.h).
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "base/result.h"
#include "render/gl_context.h"

struct gbm_bo;
struct gbm_device;
struct gbm_surface;

namespace vt::render {

class KmsGbmSurface {
 public:
  // Makes the GBM device on `fd` (a KMS card's, which the caller keeps open for the surface's
  // life), the surface of `width` x `height` pixels and checks that EGL draws into it
  // (CheckGbmWindowSupport). The error names `device` and the call: "gbm_create_device failed:
  // ...", "gbm_surface_create ... failed", or EGL's.
  static Result<std::unique_ptr<KmsGbmSurface>> Create(int fd, const std::string& device, int width,
                                                       int height);
  // Ends the device's EGL display, destroys the surface and the device. The EGL surface made on
  // the window (the renderer's context) must be gone: destroying it destroys the bos, and with
  // them their framebuffers; a bo still locked is not released (it no longer exists).
  ~KmsGbmSurface();
  KmsGbmSurface(const KmsGbmSurface&) = delete;
  KmsGbmSurface& operator=(const KmsGbmSurface&) = delete;

  // The handles for GlContextOptions::window.
  NativeWindow window() const;

  // A locked buffer and the framebuffer that shows it.
  struct Scanout {
    gbm_bo* bo = nullptr;
    uint32_t fb = 0;
  };
  // After a swap: locks the bo it drew (gbm_surface_lock_front_buffer) and gives its
  // framebuffer, made with drmModeAddFB2 when this bo is new. Fails naming the call (no frame
  // was swapped, or the card refused the buffer; the bo is then released again).
  Result<Scanout> LockFront();
  // Hands `bo` (locked, non-null) back to be drawn into again: the screen has left it.
  void Release(gbm_bo* bo);

  // Framebuffers made so far (one per bo the surface has used: at most its buffer count).
  int framebuffers_made() const { return framebuffers_made_; }

 private:
  KmsGbmSurface() = default;

  std::string device_;
  int fd_ = -1;
  ::gbm_device* gbm_ = nullptr;
  ::gbm_surface* surface_ = nullptr;
  int framebuffers_made_ = 0;
};

}  // namespace vt::render
