#include "render/kms_gbm_surface.h"

#include <gbm.h>
#include <xf86drmMode.h>

#include <cerrno>

#include "base/errno_text.h"
#include "render/kms_card.h"

namespace vt::render {
namespace {

// The DRM framebuffer of one bo, in the bo's user data: removed when GBM destroys the bo (with
// the EGL surface), while the card's descriptor is still open (the sink outlives the context).
struct BoFramebuffer {
  int fd = -1;
  uint32_t fb = 0;
};

void DestroyBoFramebuffer(gbm_bo*, void* data) {
  auto* framebuffer = static_cast<BoFramebuffer*>(data);
  drmModeRmFB(framebuffer->fd, framebuffer->fb);
  delete framebuffer;
}

}  // namespace

Result<std::unique_ptr<KmsGbmSurface>> KmsGbmSurface::Create(int fd, const std::string& device,
                                                             int width, int height) {
  std::unique_ptr<KmsGbmSurface> surface(new KmsGbmSurface);
  surface->device_ = device;
  surface->fd_ = fd;
  errno = 0;
  surface->gbm_ = gbm_create_device(fd);
  if (surface->gbm_ == nullptr) {
    return Error{device, 0,
                 "gbm_create_device failed: " +
                     (errno != 0 ? ErrnoText() : std::string("no GBM back end for this device"))};
  }
  surface->surface_ =
      gbm_surface_create(surface->gbm_, static_cast<uint32_t>(width), static_cast<uint32_t>(height),
                         GBM_FORMAT_XRGB8888, GBM_BO_USE_SCANOUT | GBM_BO_USE_RENDERING);
  if (surface->surface_ == nullptr) {
    return Error{device, 0,
                 "gbm_surface_create(" + std::to_string(width) + "x" + std::to_string(height) +
                     ", XRGB8888, scanout and rendering) failed: " + ErrnoText()};
  }
  auto supported = CheckGbmWindowSupport(surface->gbm_, GBM_FORMAT_XRGB8888);
  if (!supported.ok()) return Error{device, 0, "EGL on GBM: " + supported.error().reason};
  return surface;
}

KmsGbmSurface::~KmsGbmSurface() {
  if (gbm_ != nullptr) TerminateGbmDisplay(gbm_);
  if (surface_ != nullptr) gbm_surface_destroy(surface_);
  if (gbm_ != nullptr) gbm_device_destroy(gbm_);
}

NativeWindow KmsGbmSurface::window() const {
  NativeWindow window;
  window.gbm_device = gbm_;
  window.gbm_surface = surface_;
  window.gbm_format = GBM_FORMAT_XRGB8888;
  return window;
}

Result<KmsGbmSurface::Scanout> KmsGbmSurface::LockFront() {
  gbm_bo* bo = gbm_surface_lock_front_buffer(surface_);
  if (bo == nullptr) {
    return Error{device_, 0, "gbm_surface_lock_front_buffer failed (no frame was swapped)"};
  }
  if (auto* known = static_cast<BoFramebuffer*>(gbm_bo_get_user_data(bo))) {
    return Scanout{bo, known->fb};
  }
  uint32_t fb = 0;
  const int error = AddOnePlaneFramebuffer(fd_, gbm_bo_get_width(bo), gbm_bo_get_height(bo),
                                           gbm_bo_get_format(bo), gbm_bo_get_handle(bo).u32,
                                           gbm_bo_get_stride(bo), &fb);
  if (error != 0) {
    gbm_surface_release_buffer(surface_, bo);
    return Error{device_, 0, "drmModeAddFB2 of a GBM buffer failed: " + ErrnoText(error)};
  }
  gbm_bo_set_user_data(bo, new BoFramebuffer{fd_, fb}, &DestroyBoFramebuffer);
  ++framebuffers_made_;
  return Scanout{bo, fb};
}

void KmsGbmSurface::Release(gbm_bo* bo) { gbm_surface_release_buffer(surface_, bo); }

}  // namespace vt::render
