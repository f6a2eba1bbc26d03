#include "daemon/core/render_thread.h"

#include <pthread.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <future>
#include <utility>

#include "base/loop_core.h"

namespace vt::daemon {

Result<std::unique_ptr<RenderThread>> RenderThread::Start(const render::RendererOptions& options,
                                                          std::unique_ptr<render::FrameSink> sink) {
  std::unique_ptr<RenderThread> thread(new RenderThread);
  thread->sink_ = std::move(sink);
  std::promise<Status> started;
  std::future<Status> ready = started.get_future();
  thread->thread_ = std::thread(&RenderThread::Run, thread.get(), options, &started);
  Status status = ready.get();
  if (!status.ok()) {
    thread->thread_.join();
    return status.error();
  }
  return thread;
}

namespace {

// The display thread gives way to the loop: a frame late by a few milliseconds is never seen,
// a tick late by them is (capture, metrics and the store run on the loop). Set before the GL
// context is made, so llvmpipe's rasterizer threads, made by this thread, inherit it.
void YieldToTheLoop() {
  pthread_setname_np(pthread_self(), "vt-render");
  StayOffTheLoopCore();
  errno = 0;
  const int nice = getpriority(PRIO_PROCESS, static_cast<id_t>(gettid()));
  if (errno != 0) return;
  if (setpriority(PRIO_PROCESS, static_cast<id_t>(gettid()),
                  std::min(nice + kRenderThreadNiceness, 19)) != 0) {
    std::fprintf(stderr, "vtherapistd: the render thread keeps the loop's priority: %s\n",
                 std::strerror(errno));
  }
}

}  // namespace

void RenderThread::Run(render::RendererOptions options, std::promise<Status>* started) {
  YieldToTheLoop();
  auto renderer = render::Renderer::TryCreate(options);
  if (!renderer) {
    started->set_value(Error{"", 0, "renderer: " + renderer.error().Message()});
    return;
  }
  description_ = std::string(render::GlBackendName(renderer->context().backend())) + ": " +
                 renderer->context().description();
  started->set_value(Status{});  // `started` is not touched again: Start has returned
  render::Image image;
  int64_t index = 0;
  for (;;) {
    std::unique_ptr<render::Scene> scene;
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      render::Scene* taken = slot_.exchange(nullptr, std::memory_order_acq_rel);
      if (taken == &stop_mark_) break;
      scene.reset(taken);
      drawing_ = scene != nullptr;
    }
    if (!scene) {
      slot_.wait(nullptr, std::memory_order_acquire);  // until a scene (or the stop) is there
      continue;
    }
    Status shown = sink_->Present(*renderer, *scene, &image, index);
    ++index;
    // Back to the loop, which frees it (drawn_); one the loop has not come by for (it stopped
    // handing scenes over) is freed here.
    delete drawn_.exchange(scene.release(), std::memory_order_acq_rel);
    {
      // Counted before drawing_ clears, so a Drain that returns sees this frame in them.
      const std::lock_guard<std::mutex> lock(mutex_);
      if (!shown.ok() && !failure_) failure_ = shown.error();
      if (!shown.ok()) failed_.fetch_add(1, std::memory_order_release);
      shown_.fetch_add(1, std::memory_order_release);
      drawing_ = false;
    }
    drained_.notify_all();
  }
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    drawing_ = false;
    ended_ = true;
  }
  drained_.notify_all();
}

RenderThread::~RenderThread() {
  render::Scene* waiting = slot_.exchange(&stop_mark_, std::memory_order_acq_rel);
  if (waiting != &stop_mark_) delete waiting;
  slot_.notify_one();
  if (thread_.joinable()) thread_.join();
  delete drawn_.exchange(nullptr, std::memory_order_acq_rel);
}

void RenderThread::Submit(render::Scene scene) {
  delete drawn_.exchange(nullptr, std::memory_order_acq_rel);  // on the thread that made it
  auto* fresh = new render::Scene(std::move(scene));
  render::Scene* replaced = slot_.exchange(fresh, std::memory_order_acq_rel);
  if (replaced != nullptr) {
    replaced_.fetch_add(1, std::memory_order_relaxed);
    delete replaced;
  }
  slot_.notify_one();
}

int64_t RenderThread::frames_shown() const { return shown_.load(std::memory_order_acquire); }

int64_t RenderThread::scenes_replaced() const {
  return replaced_.load(std::memory_order_relaxed);
}

std::optional<Error> RenderThread::TakeFailure(int64_t* failed) {
  *failed = 0;
  if (failed_.load(std::memory_order_acquire) == 0) return std::nullopt;  // the tick's case
  const std::lock_guard<std::mutex> lock(mutex_);
  *failed = failed_.exchange(0, std::memory_order_acq_rel);
  std::optional<Error> failure = std::move(failure_);
  failure_.reset();
  return failure;
}

void RenderThread::Drain() {
  std::unique_lock<std::mutex> lock(mutex_);
  drained_.wait(lock, [this] {
    return ended_ || (slot_.load(std::memory_order_acquire) == nullptr && !drawing_);
  });
}

}  // namespace vt::daemon
