// The kiosk's frames drawn on a thread of their own (issue #21): the loop builds the tick's scene
// and hands it over; this thread draws it and shows it through the sink at its own pace. One
// slot, newest wins: a scene not drawn yet is replaced by the next, so a slow frame (llvmpipe on
// a board three times slower than this machine, a PNG being written) never delays capture,
// metrics or the store, and the screen shows the newest state, never a backlog.
//
// The GL context belongs to the thread that makes it, so the renderer is made, used and
// destroyed on this thread only; the sink is used only here after it is handed over. The thread
// runs off the loop's core when it has one (base/loop_core.h) and below its priority
// (kRenderThreadNiceness), and the loop's side of the hand-over
// takes no lock, so a display thread that waits for a core never holds the loop up.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <future>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "base/result.h"
#include "render/frame_sink.h"
#include "render/renderer.h"
#include "render/scene.h"

namespace vt::daemon {

// How much lower the display thread's priority is than the loop's (nice steps, Linux
// setpriority): the display gives way to the loop's helpers on the cores they share. It does not
// keep a frame off the loop's core (measured: it still preempted the loop for milliseconds);
// base/loop_core.h does that.
inline constexpr int kRenderThreadNiceness = 10;

class RenderThread {
 public:
  // Starts the thread, which makes the renderer of `options` and then waits for scenes; returns
  // once the renderer is made, or its error (the thread has then ended).
  static Result<std::unique_ptr<RenderThread>> Start(const render::RendererOptions& options,
                                                     std::unique_ptr<render::FrameSink> sink);
  // Stops after the frame being drawn, if any (a scene waiting is dropped) and joins.
  ~RenderThread();
  RenderThread(const RenderThread&) = delete;
  RenderThread& operator=(const RenderThread&) = delete;

  // Hands `scene` over, replacing one not drawn yet. Never waits for a frame, nor for a lock.
  void Submit(render::Scene scene);

  // Frames drawn and handed to the sink (failed ones included: the index advances, so a PNG
  // sequence's gaps show the lost frames), scenes replaced before they were drawn.
  int64_t frames_shown() const;
  int64_t scenes_replaced() const;
  // The errors of frames that failed since the last call (the first of them), and how many.
  std::optional<Error> TakeFailure(int64_t* failed);
  // The GL back end and renderer ("egl-device: llvmpipe (...)").
  const std::string& description() const { return description_; }
  // Waits until every scene submitted so far is drawn or replaced (tests, shutdown).
  void Drain();

 private:
  RenderThread() = default;
  void Run(render::RendererOptions options, std::promise<Status>* started);

  std::unique_ptr<render::FrameSink> sink_;
  std::string description_;
  // The one slot: the scene waiting to be drawn (owned; null when none, &stop_mark_ once
  // stopping). The loop's side (Submit, and TakeFailure while no frame failed) touches only
  // atomics: it never waits for a lock the display thread, at a lower priority, might hold.
  std::atomic<render::Scene*> slot_{nullptr};
  render::Scene stop_mark_;
  // The scene last drawn, handed back for the loop to free at its next Submit: the loop's thread
  // allocated it, and freeing it here would take that thread's malloc arena lock, which the loop
  // then waited for whenever the display thread was descheduled holding it.
  std::atomic<render::Scene*> drawn_{nullptr};
  std::atomic<int64_t> shown_{0};
  std::atomic<int64_t> replaced_{0};
  std::atomic<int64_t> failed_{0};  // since the last TakeFailure
  // The display thread's state for Drain, and the first failure since the last TakeFailure.
  mutable std::mutex mutex_;
  std::condition_variable drained_;  // a frame ended, or the thread did
  bool drawing_ = false;
  bool ended_ = false;
  std::optional<Error> failure_;
  std::thread thread_;
};

}  // namespace vt::daemon
