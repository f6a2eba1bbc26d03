#include "render/kms_card.h"

#include <drm_fourcc.h>
#include <fcntl.h>
#include <poll.h>
#include <unistd.h>
#include <xf86drm.h>
#include <xf86drmMode.h>

#include <cerrno>
#include <chrono>
#include <utility>

#include "base/errno_text.h"

namespace vt::render {
namespace {

// The errno of a failed libdrm mode-setting call, which returns -errno.
int DrmErrno(int returned) { return returned < 0 ? -returned : errno; }
// Its text.
std::string DrmErrorText(int returned) { return ErrnoText(DrmErrno(returned)); }

// EBUSY and EACCES from a mode set or flip mean another process holds DRM master (a compositor
// started on the card, a VT switch to one).
bool IsTaken(int returned) {
  const int error = DrmErrno(returned);
  return error == EBUSY || error == EACCES || error == EPERM;
}

void OnPageFlip(int, unsigned, unsigned, unsigned, void* data) {
  *static_cast<bool*>(data) = false;
}

}  // namespace

int AddOnePlaneFramebuffer(int fd, uint32_t width, uint32_t height, uint32_t format,
                           uint32_t handle, uint32_t pitch, uint32_t* fb) {
  const uint32_t handles[4] = {handle, 0, 0, 0};
  const uint32_t pitches[4] = {pitch, 0, 0, 0};
  const uint32_t offsets[4] = {0, 0, 0, 0};
  const int added = drmModeAddFB2(fd, width, height, format, handles, pitches, offsets, fb, 0);
  return added == 0 ? 0 : DrmErrno(added);
}

struct KmsCard::State {
  std::string device;
  int fd = -1;
  uint32_t connector = 0;
  uint32_t crtc = 0;
  drmModeModeInfo mode{};
  drmModeCrtc* saved_crtc = nullptr;
  bool flip_pending = false;

  ~State() {
    if (fd < 0) return;
    Restore();
    close(fd);
  }

  void Restore() {
    if (flip_pending) (void)Wait(kFlipTimeoutMs);  // best effort while closing
    if (saved_crtc == nullptr) return;
    drmModeSetCrtc(fd, saved_crtc->crtc_id, saved_crtc->buffer_id, saved_crtc->x, saved_crtc->y,
                   &connector, 1, &saved_crtc->mode);
    drmModeFreeCrtc(saved_crtc);
    saved_crtc = nullptr;
  }

  Error Fail(const std::string& what) const { return Error{device, 0, what}; }

  Result<bool> Wait(int timeout_ms) {
    drmEventContext events{};
    events.version = 2;
    events.page_flip_handler = &OnPageFlip;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
    while (flip_pending) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
                            deadline - std::chrono::steady_clock::now())
                            .count();
      if (left <= 0) return false;
      pollfd poll_fd{fd, POLLIN, 0};
      const int ready = poll(&poll_fd, 1, static_cast<int>(left));
      if (ready < 0 && errno == EINTR) continue;
      if (ready < 0) return Fail("poll for the page flip failed: " + ErrnoText());
      if (ready == 0) return false;
      if (drmHandleEvent(fd, &events) != 0) return Fail("drmHandleEvent failed: " + ErrnoText());
    }
    return true;
  }

  // Checks that the open card speaks KMS: a DRM device (drmGetVersion) with mode-setting
  // resources (a render node, or a GPU without outputs, has none).
  Status CheckKms() const {
    drmVersion* version = drmGetVersion(fd);
    if (version == nullptr)
      return Fail("not a KMS device (drmGetVersion failed: " + ErrnoText() + ")");
    drmFreeVersion(version);
    if (!drmIsKMS(fd)) {
      return Fail(
          "not a KMS device (no CRTC, connector or encoder: a render node or a GPU "
          "without outputs?)");
    }
    return {};
  }

  // Picks a connected connector, a mode and a CRTC that can drive it.
  Status PickOutput(const KmsOptions& options) {
    drmModeRes* resources = drmModeGetResources(fd);
    if (resources == nullptr) {
      return Fail("not a KMS device (drmModeGetResources failed: " + ErrnoText() + ")");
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

  // The first process to open a card is its DRM master; one opened while a compositor (or
  // another vtherapistd) holds it is not, and may not take it.
  Status TakeMaster() const {
    if (drmIsMaster(fd)) return {};
    if (drmSetMaster(fd) == 0) return {};
    return Fail(
        "busy: DRM master is held by another process (a compositor, or another "
        "vtherapistd, on this card): drmSetMaster failed: " +
        ErrnoText());
  }

  // Opens `path` and makes it the card: checked, an output picked, master taken.
  Status Claim(const std::string& path, const KmsOptions& options) {
    device = path;
    fd = open(path.c_str(), O_RDWR | O_CLOEXEC);
    if (fd < 0) return Fail("cannot open the DRM device: " + ErrnoText());
    auto claimed = CheckKms();
    if (claimed.ok()) claimed = PickOutput(options);
    if (claimed.ok()) claimed = TakeMaster();
    if (!claimed.ok()) {
      close(fd);
      fd = -1;
      crtc = 0;
    }
    return claimed;
  }
};

KmsCard::KmsCard(std::unique_ptr<State> state) : state_(std::move(state)) {}
KmsCard::~KmsCard() = default;

Result<std::unique_ptr<KmsCard>> KmsCard::Open(const KmsOptions& options) {
  auto state = std::make_unique<State>();
  if (!options.device.empty()) {
    auto claimed = state->Claim(options.device, options);
    if (!claimed.ok()) return claimed.error();
  } else {
    std::string tried;
    for (int card = 0; card < 8 && state->fd < 0; ++card) {
      const std::string path = "/dev/dri/card" + std::to_string(card);
      auto claimed = state->Claim(path, options);
      // A card that is not there is worth naming only when none is (card0).
      if (!claimed.ok() && (card == 0 || access(path.c_str(), F_OK) == 0)) {
        tried += (tried.empty() ? "" : "; ") + claimed.error().Message();
      }
    }
    if (state->fd < 0) return Error{"", 0, "no usable DRM device (" + tried + ")"};
  }
  state->saved_crtc = drmModeGetCrtc(state->fd, state->crtc);
  return std::unique_ptr<KmsCard>(new KmsCard(std::move(state)));
}

int KmsCard::fd() const { return state_->fd; }
const std::string& KmsCard::device() const { return state_->device; }
int KmsCard::mode_width() const { return state_->mode.hdisplay; }
int KmsCard::mode_height() const { return state_->mode.vdisplay; }
Error KmsCard::Fail(const std::string& what) const { return state_->Fail(what); }
bool KmsCard::flip_pending() const { return state_->flip_pending; }

Result<uint32_t> KmsCard::AddFramebuffer(uint32_t handle, uint32_t pitch) const {
  uint32_t fb = 0;
  const int error = AddOnePlaneFramebuffer(state_->fd, state_->mode.hdisplay, state_->mode.vdisplay,
                                           DRM_FORMAT_XRGB8888, handle, pitch, &fb);
  if (error != 0) return Fail("drmModeAddFB2 (XRGB8888) failed: " + ErrnoText(error));
  return fb;
}

Status KmsCard::SetMode(uint32_t fb) {
  State& s = *state_;
  const int set = drmModeSetCrtc(s.fd, s.crtc, fb, 0, 0, &s.connector, 1, &s.mode);
  if (set == 0) return {};
  if (IsTaken(set)) {
    return Fail("busy: drmModeSetCrtc failed (another process holds DRM master): " +
                DrmErrorText(set));
  }
  return Fail("drmModeSetCrtc failed: " + DrmErrorText(set));
}

Status KmsCard::QueueFlip(uint32_t fb) {
  State& s = *state_;
  if (s.flip_pending) return Fail("a page flip is already in flight");
  const int flipped = drmModePageFlip(s.fd, s.crtc, fb, DRM_MODE_PAGE_FLIP_EVENT, &s.flip_pending);
  if (flipped == 0) {
    s.flip_pending = true;
    return {};
  }
  if (IsTaken(flipped)) {
    return Fail(
        "busy: drmModePageFlip failed (another process took DRM master, or the last flip "
        "never completed): " +
        DrmErrorText(flipped));
  }
  return Fail("drmModePageFlip failed: " + DrmErrorText(flipped));
}

Result<bool> KmsCard::WaitForFlip(int timeout_ms) { return state_->Wait(timeout_ms); }
void KmsCard::RestoreConsole() { state_->Restore(); }

}  // namespace vt::render
