#include "daemon/core/render_thread.h"

#include <future>
#include <utility>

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

void RenderThread::Run(render::RendererOptions options, std::promise<Status>* started) {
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
    render::Scene scene;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [this] { return stop_ || slot_.has_value(); });
      if (stop_) break;
      scene = std::move(*slot_);
      slot_.reset();
      drawing_ = true;
    }
    Status shown = sink_->Present(*renderer, scene, &image, index);
    ++index;
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      drawing_ = false;
      ++shown_;
      if (!shown.ok()) {
        ++failed_;
        if (!failure_) failure_ = shown.error();
      }
    }
    drained_.notify_all();
  }
  drained_.notify_all();
}

RenderThread::~RenderThread() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_one();
  if (thread_.joinable()) thread_.join();
}

void RenderThread::Submit(render::Scene scene) {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (slot_) ++replaced_;
    slot_ = std::move(scene);
  }
  wake_.notify_one();
}

int64_t RenderThread::frames_shown() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return shown_;
}

int64_t RenderThread::scenes_replaced() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return replaced_;
}

std::optional<Error> RenderThread::TakeFailure(int64_t* failed) {
  const std::lock_guard<std::mutex> lock(mutex_);
  *failed = failed_;
  failed_ = 0;
  std::optional<Error> failure = std::move(failure_);
  failure_.reset();
  return failure;
}

void RenderThread::Drain() {
  std::unique_lock<std::mutex> lock(mutex_);
  drained_.wait(lock, [this] { return stop_ || (!slot_ && !drawing_); });
}

}  // namespace vt::daemon
