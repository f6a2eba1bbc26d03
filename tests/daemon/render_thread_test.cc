// The kiosk's render thread: frames are drawn and shown on its own thread; a scene handed over
// while one is being drawn waits in the one slot and a newer one replaces it (newest wins), so
// handing over never waits for a slow sink; a failing frame is reported to the next hand-over;
// a renderer that cannot be made is the start's error.
#include "daemon/core/render_thread.h"

#include <gtest/gtest.h>
#include <sched.h>

#include <condition_variable>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

#include "base/loop_core.h"

namespace vt::daemon {
namespace {

// A sink that records each frame's top-left colour and the thread that showed it, and can be
// held inside Show until released.
class HeldSink final : public render::FrameSink {
 public:
  struct Shared {
    std::mutex mutex;
    std::condition_variable changed;
    bool hold = false;
    bool inside = false;
    bool fail = false;
    std::vector<int> reds;  // the first pixel's red, per frame shown
    std::thread::id thread;
    cpu_set_t cores;  // those of the thread that showed the last frame
  };
  explicit HeldSink(Shared* shared) : shared_(shared) {}

  Status Show(const render::Image& frame, int64_t) override {
    std::unique_lock<std::mutex> lock(shared_->mutex);
    shared_->inside = true;
    shared_->changed.notify_all();
    shared_->changed.wait(lock, [this] { return !shared_->hold; });
    shared_->inside = false;
    shared_->reds.push_back(frame.Pixel(0, 0)[0]);
    shared_->thread = std::this_thread::get_id();
    sched_getaffinity(0, sizeof shared_->cores, &shared_->cores);
    if (shared_->fail) return Error{"/dev/held", 0, "the sink refused the frame"};
    return {};
  }
  std::string_view name() const override { return "held"; }

 private:
  Shared* shared_;
};

render::RendererOptions SmallRenderer() {
  render::RendererOptions options;
  options.width = 32;
  options.height = 32;
  options.samples = 0;
  return options;
}

// A scene that is only a background whose red is `red` / 255.
render::Scene Coloured(int red) {
  render::Scene scene;
  scene.background = {static_cast<float>(red) / 255.0f, 0.5f, 0.5f, 1.0f};
  return scene;
}

TEST(RenderThread, ANewerSceneReplacesOneNotDrawnYetAndHandingOverNeverWaits) {
  HeldSink::Shared shared;
  auto thread = RenderThread::Start(SmallRenderer(), std::make_unique<HeldSink>(&shared));
  ASSERT_TRUE(thread) << thread.error().Message();
  EXPECT_FALSE((*thread)->description().empty());
  {
    const std::lock_guard<std::mutex> lock(shared.mutex);
    shared.hold = true;
  }
  (*thread)->Submit(Coloured(10));
  {
    // The first frame is in the sink, held there.
    std::unique_lock<std::mutex> lock(shared.mutex);
    shared.changed.wait(lock, [&] { return shared.inside; });
  }
  // While it is held, these hand-overs return (this thread is never the one drawing), and each
  // replaces the one before it in the slot.
  for (int red : {60, 110, 160, 210}) (*thread)->Submit(Coloured(red));
  EXPECT_EQ((*thread)->scenes_replaced(), 3);
  {
    const std::lock_guard<std::mutex> lock(shared.mutex);
    shared.hold = false;
  }
  shared.changed.notify_all();
  (*thread)->Drain();
  EXPECT_EQ((*thread)->frames_shown(), 2);
  const std::lock_guard<std::mutex> lock(shared.mutex);
  ASSERT_EQ(shared.reds.size(), 2u);
  EXPECT_NEAR(shared.reds[0], 10, 2);
  EXPECT_NEAR(shared.reds[1], 210, 2) << "the newest scene is the one drawn";
  EXPECT_NE(shared.thread, std::this_thread::get_id());
}

TEST(RenderThread, AFailedFrameIsReportedOnceAndDrawingGoesOn) {
  HeldSink::Shared shared;
  shared.fail = true;
  auto thread = RenderThread::Start(SmallRenderer(), std::make_unique<HeldSink>(&shared));
  ASSERT_TRUE(thread) << thread.error().Message();
  (*thread)->Submit(Coloured(20));
  (*thread)->Drain();
  int64_t failed = 0;
  auto failure = (*thread)->TakeFailure(&failed);
  ASSERT_TRUE(failure.has_value());
  EXPECT_EQ(failed, 1);
  EXPECT_EQ(failure->Message(), "/dev/held: the sink refused the frame");
  EXPECT_FALSE((*thread)->TakeFailure(&failed).has_value());
  EXPECT_EQ(failed, 0);
  {
    const std::lock_guard<std::mutex> lock(shared.mutex);
    shared.fail = false;
  }
  (*thread)->Submit(Coloured(40));
  (*thread)->Drain();
  EXPECT_EQ((*thread)->frames_shown(), 2);
  EXPECT_FALSE((*thread)->TakeFailure(&failed).has_value());
}

TEST(RenderThread, ARendererThatCannotBeMadeIsTheStartsError) {
  HeldSink::Shared shared;
  render::RendererOptions options = SmallRenderer();
  options.width = 4;
  auto thread = RenderThread::Start(options, std::make_unique<HeldSink>(&shared));
  ASSERT_FALSE(thread);
  EXPECT_NE(thread.error().Message().find("4x32"), std::string::npos) << thread.error().Message();
}

// While a loop holds a core of its own, frames are drawn on the other cores, so a frame being
// drawn never takes the loop's core (base/loop_core.h).
TEST(RenderThread, DrawsOffTheLoopsCore) {
  const LoopCore loop;
  if (!loop.reserved()) GTEST_SKIP() << "one core: nothing to keep off";
  HeldSink::Shared shared;
  auto thread = RenderThread::Start(SmallRenderer(), std::make_unique<HeldSink>(&shared));
  ASSERT_TRUE(thread) << thread.error().Message();
  (*thread)->Submit(Coloured(30));
  (*thread)->Drain();
  const std::lock_guard<std::mutex> lock(shared.mutex);
  ASSERT_EQ(shared.reds.size(), 1u);
  EXPECT_FALSE(CPU_ISSET(loop.core(), &shared.cores));
  EXPECT_GE(CPU_COUNT(&shared.cores), 1);
}

}  // namespace
}  // namespace vt::daemon
