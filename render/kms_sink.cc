#include "render/kms_sink.h"

#include <gbm.h>

#include <cstdio>
#include <stdexcept>
#include <utility>

#include "render/kms_dumb_buffers.h"
#include "render/kms_flip_chain.h"
#include "render/kms_gbm_surface.h"

namespace vt::render {

// Destroyed in reverse: the buffers (GBM surface or dumb buffers) before the card they live on.
struct KmsSink::State {
  std::unique_ptr<KmsCard> card;
  // One of the two paths.
  std::unique_ptr<KmsGbmSurface> gbm;
  FlipChain<gbm_bo> gbm_chain;
  std::unique_ptr<KmsDumbBuffers> dumb;
  FlipChain<DumbBuffer> dumb_chain;
};

KmsSink::KmsSink(std::unique_ptr<State> state) : state_(std::move(state)) {}

KmsSink::~KmsSink() {
  // The console back while the last frame's framebuffer is still there (the dumb buffers; GBM's
  // went with the renderer's EGL surface), then the buffers, then the card.
  state_->card->RestoreConsole();
}

Result<std::unique_ptr<KmsSink>> KmsSink::TryOpen(const KmsOptions& options) {
  auto card = KmsCard::Open(options);
  if (!card.ok()) return card.error();
  auto state = std::make_unique<State>();
  state->card = std::move(*card);
  const KmsCard& opened = *state->card;
  if (options.draw_through_gbm) {
    auto gbm = KmsGbmSurface::Create(opened.fd(), opened.device(), opened.mode_width(),
                                     opened.mode_height());
    if (gbm.ok()) {
      state->gbm = std::move(*gbm);
      return std::unique_ptr<KmsSink>(new KmsSink(std::move(state)));
    }
    std::fprintf(stderr,
                 "vtherapist: kms: no GBM scanout buffers, frames are drawn offscreen and copied "
                 "into dumb buffers: %s\n",
                 gbm.error().Message().c_str());
  }
  auto dumb = KmsDumbBuffers::Create(opened);
  if (!dumb.ok()) return dumb.error();
  state->dumb = std::move(*dumb);
  // Black at once, and a card another process holds fails here rather than at the first frame.
  DumbBuffer* first = state->dumb->buffer(0);
  auto set = state->card->SetMode(first->fb);
  if (!set.ok()) return set.error();
  state->dumb_chain.Shown(first);
  return std::unique_ptr<KmsSink>(new KmsSink(std::move(state)));
}

std::unique_ptr<KmsSink> KmsSink::Open(const KmsOptions& options) {
  auto sink = TryOpen(options);
  if (!sink.ok()) throw std::runtime_error("KMS display: " + sink.error().Message());
  return std::move(sink.value());
}

int KmsSink::mode_width() const { return state_->card->mode_width(); }
int KmsSink::mode_height() const { return state_->card->mode_height(); }
bool KmsSink::draws_through_gbm() const { return state_->gbm != nullptr; }

std::string KmsSink::Describe() const {
  return state_->card->device() + " " + std::to_string(mode_width()) + "x" +
         std::to_string(mode_height()) +
         (draws_through_gbm() ? ", GBM scanout buffers" : ", dumb buffers");
}

NativeWindow KmsSink::window() const {
  return state_->gbm ? state_->gbm->window() : NativeWindow{};
}

Error KmsSink::Stop(const Error& why) {
  stopped_ = true;
  return Error{why.file, why.line, why.reason + "; no more frames are drawn"};
}

Status KmsSink::FinishFlip() {
  State& s = *state_;
  if (!s.card->flip_pending()) return {};
  auto done = s.card->WaitForFlip(kFlipTimeoutMs);
  if (!done.ok()) return Stop(done.error());
  if (!*done) {
    return Stop(s.card->Fail("the page flip did not complete within " +
                             std::to_string(kFlipTimeoutMs) +
                             " ms (the display stopped answering)"));
  }
  if (s.gbm) {
    // The screen left the old front: it may be drawn into again.
    if (gbm_bo* left = s.gbm_chain.Flipped()) s.gbm->Release(left);
  } else {
    s.dumb_chain.Flipped();  // the two dumb buffers are reused in turn
  }
  return {};
}

Status KmsSink::Present(Renderer& renderer, const Scene& scene, Image* image, int64_t index) {
  State& s = *state_;
  if (!s.gbm) return FrameSink::Present(renderer, scene, image, index);
  if (stopped_) return {};
  // Waiting here, not right after queuing, overlaps the wait for the vertical blank with the
  // building of this scene; the surface has buffers to draw into besides the front and the
  // pending one.
  auto finished = FinishFlip();
  if (!finished.ok()) return finished;
  auto drawn = renderer.DrawToWindow(scene, s.card->mode_width(), s.card->mode_height());
  if (!drawn.ok()) return drawn;
  // A swapped frame that cannot be locked or shown (the card refuses the buffer) fails the same
  // way on every frame: stop once rather than fail each one.
  auto scanout = s.gbm->LockFront();
  if (!scanout.ok()) return Stop(scanout.error());
  if (s.gbm_chain.needs_mode_set()) {
    auto set = s.card->SetMode(scanout->fb);
    if (!set.ok()) {
      s.gbm->Release(scanout->bo);
      return Stop(set.error());
    }
    s.gbm_chain.Shown(scanout->bo);  // nothing was on the screen before: none to hand back
    return {};
  }
  auto queued = s.card->QueueFlip(scanout->fb);
  if (!queued.ok()) {
    s.gbm->Release(scanout->bo);
    return Stop(queued.error());
  }
  s.gbm_chain.Queued(scanout->bo);
  return {};
}

Status KmsSink::Show(const Image& frame, int64_t) {
  State& s = *state_;
  if (!s.dumb) {
    return s.card->Fail("the kms sink draws into GBM buffers (Present), not from images");
  }
  if (stopped_) return {};
  auto finished = FinishFlip();
  if (!finished.ok()) return finished;
  DumbBuffer* back = s.dumb->other(s.dumb_chain.front());
  s.dumb->Copy(frame, back);
  auto queued = s.card->QueueFlip(back->fb);
  if (!queued.ok()) return Stop(queued.error());
  s.dumb_chain.Queued(back);
  return {};
}

}  // namespace vt::render
