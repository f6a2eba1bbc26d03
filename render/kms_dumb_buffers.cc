#include "render/kms_dumb_buffers.h"

#include <sys/mman.h>
#include <xf86drm.h>
#include <xf86drmMode.h>

#include <algorithm>
#include <cstring>

#include "base/errno_text.h"

namespace vt::render {
namespace {

Status MakeBuffer(const KmsCard& card, DumbBuffer* buffer) {
  drm_mode_create_dumb create{};
  create.width = static_cast<uint32_t>(card.mode_width());
  create.height = static_cast<uint32_t>(card.mode_height());
  create.bpp = 32;
  if (drmIoctl(card.fd(), DRM_IOCTL_MODE_CREATE_DUMB, &create) != 0) {
    return card.Fail("DRM_IOCTL_MODE_CREATE_DUMB failed: " + ErrnoText());
  }
  buffer->handle = create.handle;
  buffer->pitch = create.pitch;
  buffer->size = create.size;
  auto fb = card.AddFramebuffer(buffer->handle, buffer->pitch);
  if (!fb.ok()) return fb.error();
  buffer->fb = *fb;
  drm_mode_map_dumb map{};
  map.handle = buffer->handle;
  if (drmIoctl(card.fd(), DRM_IOCTL_MODE_MAP_DUMB, &map) != 0) {
    return card.Fail("DRM_IOCTL_MODE_MAP_DUMB failed: " + ErrnoText());
  }
  void* pixels = mmap(nullptr, buffer->size, PROT_READ | PROT_WRITE, MAP_SHARED, card.fd(),
                      static_cast<off_t>(map.offset));
  if (pixels == MAP_FAILED) return card.Fail("mmap of the dumb buffer failed: " + ErrnoText());
  buffer->pixels = static_cast<uint8_t*>(pixels);
  std::memset(buffer->pixels, 0, buffer->size);
  return {};
}

}  // namespace

Result<std::unique_ptr<KmsDumbBuffers>> KmsDumbBuffers::Create(const KmsCard& card) {
  std::unique_ptr<KmsDumbBuffers> buffers(new KmsDumbBuffers(card));
  for (DumbBuffer& buffer : buffers->buffers_) {
    auto made = MakeBuffer(card, &buffer);
    if (!made.ok()) return made.error();
  }
  return buffers;
}

KmsDumbBuffers::~KmsDumbBuffers() {
  for (DumbBuffer& buffer : buffers_) {
    if (buffer.pixels != nullptr) munmap(buffer.pixels, buffer.size);
    if (buffer.fb != 0) drmModeRmFB(card_.fd(), buffer.fb);
    if (buffer.handle != 0) {
      drm_mode_destroy_dumb destroy{};
      destroy.handle = buffer.handle;
      drmIoctl(card_.fd(), DRM_IOCTL_MODE_DESTROY_DUMB, &destroy);
    }
  }
}

void KmsDumbBuffers::Copy(const Image& frame, DumbBuffer* buffer) const {
  const int mode_w = card_.mode_width();
  const int mode_h = card_.mode_height();
  // Centred: offsets into the frame (crop) or into the buffer (letter-box).
  const int copy_w = std::min(mode_w, frame.width);
  const int copy_h = std::min(mode_h, frame.height);
  const int src_x = (frame.width - copy_w) / 2;
  const int src_y = (frame.height - copy_h) / 2;
  const int dst_x = (mode_w - copy_w) / 2;
  const int dst_y = (mode_h - copy_h) / 2;
  for (int y = 0; y < copy_h; ++y) {
    const uint8_t* src = frame.Pixel(src_x, src_y + y);
    auto* dst = reinterpret_cast<uint32_t*>(buffer->pixels +
                                            static_cast<size_t>(dst_y + y) * buffer->pitch) +
                dst_x;
    // XRGB8888, little-endian: the 32-bit word is 0x00RRGGBB.
    for (int x = 0; x < copy_w; ++x, src += 4) {
      dst[x] = (uint32_t{src[0]} << 16) | (uint32_t{src[1]} << 8) | uint32_t{src[2]};
    }
  }
}

}  // namespace vt::render
