#include "render/kms_sink.h"

#include <fcntl.h>
#include <poll.h>
#include <sys/mman.h>
#include <unistd.h>
#include <xf86drm.h>
#include <xf86drmMode.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <utility>

#include "base/errno_text.h"

namespace vt::render {
namespace {

// How long Show waits for the previous flip before giving up on the frame, milliseconds (a
// 60 Hz display flips within 17 ms; more means the display is gone).
constexpr int kFlipTimeoutMs = 100;

struct DumbBuffer {
  uint32_t handle = 0;
  uint32_t pitch = 0;
  uint64_t size = 0;
  uint32_t fb = 0;
  uint8_t* pixels = nullptr;
};

void OnPageFlip(int, unsigned, unsigned, unsigned, void* data) {
  *static_cast<bool*>(data) = false;
}

}  // namespace

struct KmsSink::State {
  std::string device;
  int fd = -1;
  uint32_t connector = 0;
  uint32_t crtc = 0;
  drmModeModeInfo mode{};
  drmModeCrtc* saved_crtc = nullptr;
  std::array<DumbBuffer, 2> buffers{};
  int front = 0;
  bool flip_pending = false;

  ~State() {
    if (fd < 0) return;
    if (flip_pending) (void)WaitForFlip();  // best effort while closing
    if (saved_crtc != nullptr) {
      // Give the screen back as it was (the console), so a stopped service leaves no frozen frame.
      drmModeSetCrtc(fd, saved_crtc->crtc_id, saved_crtc->buffer_id, saved_crtc->x, saved_crtc->y,
                     &connector, 1, &saved_crtc->mode);
      drmModeFreeCrtc(saved_crtc);
    }
    for (DumbBuffer& buffer : buffers) {
      if (buffer.pixels != nullptr) munmap(buffer.pixels, buffer.size);
      if (buffer.fb != 0) drmModeRmFB(fd, buffer.fb);
      if (buffer.handle != 0) {
        drm_mode_destroy_dumb destroy{};
        destroy.handle = buffer.handle;
        drmIoctl(fd, DRM_IOCTL_MODE_DESTROY_DUMB, &destroy);
      }
    }
    close(fd);
  }

  Error Fail(const std::string& what) const { return Error{device, 0, what}; }

  Status WaitForFlip() {
    drmEventContext events{};
    events.version = 2;
    events.page_flip_handler = &OnPageFlip;
    while (flip_pending) {
      pollfd poll_fd{fd, POLLIN, 0};
      const int ready = poll(&poll_fd, 1, kFlipTimeoutMs);
      if (ready < 0 && errno == EINTR) continue;
      if (ready <= 0) {
        flip_pending = false;  // the display will not answer; carry on with the next frame
        return Fail(ready == 0 ? "page flip did not complete within 100 ms"
                               : "poll failed: " + ErrnoText());
      }
      if (drmHandleEvent(fd, &events) != 0) {
        flip_pending = false;
        return Fail("drmHandleEvent failed: " + ErrnoText());
      }
    }
    return {};
  }

  Status MakeBuffer(DumbBuffer* buffer) {
    drm_mode_create_dumb create{};
    create.width = mode.hdisplay;
    create.height = mode.vdisplay;
    create.bpp = 32;
    if (drmIoctl(fd, DRM_IOCTL_MODE_CREATE_DUMB, &create) != 0) {
      return Fail("DRM_IOCTL_MODE_CREATE_DUMB failed: " + ErrnoText());
    }
    buffer->handle = create.handle;
    buffer->pitch = create.pitch;
    buffer->size = create.size;
    if (drmModeAddFB(fd, mode.hdisplay, mode.vdisplay, 24, 32, buffer->pitch, buffer->handle,
                     &buffer->fb) != 0) {
      return Fail("drmModeAddFB failed: " + ErrnoText());
    }
    drm_mode_map_dumb map{};
    map.handle = buffer->handle;
    if (drmIoctl(fd, DRM_IOCTL_MODE_MAP_DUMB, &map) != 0) {
      return Fail("DRM_IOCTL_MODE_MAP_DUMB failed: " + ErrnoText());
    }
    void* pixels = mmap(nullptr, buffer->size, PROT_READ | PROT_WRITE, MAP_SHARED, fd,
                        static_cast<off_t>(map.offset));
    if (pixels == MAP_FAILED) return Fail("mmap of the dumb buffer failed: " + ErrnoText());
    buffer->pixels = static_cast<uint8_t*>(pixels);
    std::memset(buffer->pixels, 0, buffer->size);
    return {};
  }

  // Picks a connected connector, a mode and a CRTC that can drive it.
  Status PickOutput(const KmsOptions& options) {
    drmModeRes* resources = drmModeGetResources(fd);
    if (resources == nullptr) {
      return Fail("drmModeGetResources failed (not a KMS device?): " + ErrnoText());
    }
    std::string why = "no connected output with a mode";
    for (int c = 0; c < resources->count_connectors && crtc == 0; ++c) {
      drmModeConnector* conn = drmModeGetConnector(fd, resources->connectors[c]);
      if (conn == nullptr) continue;
      if (conn->connection == DRM_MODE_CONNECTED && conn->count_modes > 0) {
        const drmModeModeInfo* chosen = &conn->modes[0];
        for (int m = 0; m < conn->count_modes; ++m) {
          if (conn->modes[m].type & DRM_MODE_TYPE_PREFERRED) chosen = &conn->modes[m];
        }
        for (int m = 0; m < conn->count_modes; ++m) {
          if (conn->modes[m].hdisplay == options.width &&
              conn->modes[m].vdisplay == options.height) {
            chosen = &conn->modes[m];
            break;
          }
        }
        // The CRTC of the current encoder, else any CRTC one of its encoders can use.
        uint32_t found = 0;
        if (drmModeEncoder* encoder = drmModeGetEncoder(fd, conn->encoder_id)) {
          found = encoder->crtc_id;
          drmModeFreeEncoder(encoder);
        }
        for (int e = 0; e < conn->count_encoders && found == 0; ++e) {
          drmModeEncoder* encoder = drmModeGetEncoder(fd, conn->encoders[e]);
          if (encoder == nullptr) continue;
          for (int k = 0; k < resources->count_crtcs; ++k) {
            if (encoder->possible_crtcs & (1u << k)) {
              found = resources->crtcs[k];
              break;
            }
          }
          drmModeFreeEncoder(encoder);
        }
        if (found != 0) {
          crtc = found;
          connector = conn->connector_id;
          mode = *chosen;
        } else {
          why = "no CRTC can drive the connected output";
        }
      }
      drmModeFreeConnector(conn);
    }
    drmModeFreeResources(resources);
    if (crtc == 0) return Fail(why);
    return {};
  }
};

KmsSink::KmsSink(std::unique_ptr<State> state) : state_(std::move(state)) {}
KmsSink::~KmsSink() = default;

Result<std::unique_ptr<KmsSink>> KmsSink::TryOpen(const KmsOptions& options) {
  auto state = std::make_unique<State>();
  std::string tried;
  if (!options.device.empty()) {
    state->device = options.device;
    state->fd = open(options.device.c_str(), O_RDWR | O_CLOEXEC);
    if (state->fd < 0) {
      return Error{options.device, 0, "cannot open the DRM device: " + ErrnoText()};
    }
    auto picked = state->PickOutput(options);
    if (!picked.ok()) return picked.error();
  } else {
    for (int card = 0; card < 8 && state->crtc == 0; ++card) {
      const std::string path = "/dev/dri/card" + std::to_string(card);
      const int fd = open(path.c_str(), O_RDWR | O_CLOEXEC);
      if (fd < 0) {
        if (card == 0) tried = path + ": " + ErrnoText();
        continue;
      }
      state->device = path;
      state->fd = fd;
      auto picked = state->PickOutput(options);
      if (picked.ok()) break;
      tried += (tried.empty() ? "" : "; ") + picked.error().Message();
      close(fd);
      state->fd = -1;
    }
    if (state->fd < 0) return Error{"", 0, "no usable DRM device (" + tried + ")"};
  }
  state->saved_crtc = drmModeGetCrtc(state->fd, state->crtc);
  for (DumbBuffer& buffer : state->buffers) {
    auto made = state->MakeBuffer(&buffer);
    if (!made.ok()) return made.error();
  }
  if (drmModeSetCrtc(state->fd, state->crtc, state->buffers[0].fb, 0, 0, &state->connector, 1,
                     &state->mode) != 0) {
    return state->Fail("drmModeSetCrtc failed (is another program DRM master?): " + ErrnoText());
  }
  return std::unique_ptr<KmsSink>(new KmsSink(std::move(state)));
}

std::unique_ptr<KmsSink> KmsSink::Open(const KmsOptions& options) {
  auto sink = TryOpen(options);
  if (!sink.ok()) throw std::runtime_error("KMS display: " + sink.error().Message());
  return std::move(sink.value());
}

int KmsSink::mode_width() const { return state_->mode.hdisplay; }
int KmsSink::mode_height() const { return state_->mode.vdisplay; }

Status KmsSink::Show(const Image& frame, int64_t) {
  State& s = *state_;
  if (s.flip_pending) {
    auto waited = s.WaitForFlip();
    if (!waited.ok()) return waited;
  }
  DumbBuffer& back = s.buffers[1 - s.front];
  const int mode_w = s.mode.hdisplay;
  const int mode_h = s.mode.vdisplay;
  // Centred: offsets into the frame (crop) or into the buffer (letter-box).
  const int copy_w = std::min(mode_w, frame.width);
  const int copy_h = std::min(mode_h, frame.height);
  const int src_x = (frame.width - copy_w) / 2;
  const int src_y = (frame.height - copy_h) / 2;
  const int dst_x = (mode_w - copy_w) / 2;
  const int dst_y = (mode_h - copy_h) / 2;
  for (int y = 0; y < copy_h; ++y) {
    const uint8_t* src = frame.Pixel(src_x, src_y + y);
    auto* dst =
        reinterpret_cast<uint32_t*>(back.pixels + static_cast<size_t>(dst_y + y) * back.pitch) +
        dst_x;
    // XRGB8888, little-endian: the 32-bit word is 0x00RRGGBB.
    for (int x = 0; x < copy_w; ++x, src += 4) {
      dst[x] = (uint32_t{src[0]} << 16) | (uint32_t{src[1]} << 8) | uint32_t{src[2]};
    }
  }
  if (drmModePageFlip(s.fd, s.crtc, back.fb, DRM_MODE_PAGE_FLIP_EVENT, &s.flip_pending) != 0) {
    return s.Fail("drmModePageFlip failed: " + ErrnoText());
  }
  s.flip_pending = true;
  s.front = 1 - s.front;
  return {};
}

}  // namespace vt::render
