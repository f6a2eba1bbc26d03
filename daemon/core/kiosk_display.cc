#include "daemon/core/kiosk_display.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <system_error>
#include <utility>

#include "render/gl_context.h"
#include "render/kms_sink.h"
#include "render/png_sink.h"
#include "render/wayland_sink.h"

namespace vt::daemon {
namespace {

// `*no_compositor` is set when the sink is "wayland" and no compositor answers.
Result<std::unique_ptr<render::FrameSink>> OpenSink(const config::RenderConfig& config,
                                                    std::string* description, bool* no_compositor) {
  if (config.sink == config::RenderSinkKind::kPng) {
    std::error_code ec;
    std::filesystem::create_directories(config.png_dir, ec);
    if (ec || !std::filesystem::is_directory(config.png_dir)) {
      return Error{
          config.png_dir, 0,
          "cannot create the PNG folder: " + (ec ? ec.message() : std::string("not a folder"))};
    }
    *description = "png " + config.png_dir;
    // Written as the loop draws them: the fast encoding (render/png_io.h).
    auto sink = std::make_unique<render::PngSink>(render::PngSink::Sequence(config.png_dir));
    sink->set_compression(render::PngCompression::kFast);
    return std::unique_ptr<render::FrameSink>(std::move(sink));
  }
  if (config.sink == config::RenderSinkKind::kWayland) {
    auto wayland = render::WaylandSink::TryOpen({config.width, config.height}, no_compositor);
    if (!wayland) return wayland.error();
    *description = "wayland " + (*wayland)->socket() + " " + std::to_string((*wayland)->width()) +
                   "x" + std::to_string((*wayland)->height());
    return std::unique_ptr<render::FrameSink>(std::move(*wayland));
  }
  render::KmsOptions options;
  options.device = config.kms_device;
  options.width = config.width;
  options.height = config.height;
  // An offscreen back end chosen in [render] draws into its own framebuffer: dumb buffers then.
  options.draw_through_gbm = config.backend == render::GlBackend::kAuto;
  auto kms = render::KmsSink::TryOpen(options);
  if (!kms) return kms.error();
  *description = "kms " + (*kms)->Describe();
  return std::unique_ptr<render::FrameSink>(std::move(*kms));
}

// llvmpipe's rasterizer threads beside the display's own thread (Mesa's LP_NUM_THREADS; its
// default is one per core): none, so a frame is drawn on the display thread alone. With two, on
// two cores, a frame took both cores at once and the loop's tracker waited for one; on one
// thread a frame costs the same CPU (scripts/appliance-real-clock: 9.9 and 10.3 ms a frame,
// against 10.5 and 10.0 with two) and takes at most one core. An LP_NUM_THREADS set is kept.
constexpr const char* kRasterizerThreads = "0";

// The avatar of body `name`; the error names the file.
Result<std::unique_ptr<render::Avatar>> OpenAvatar(const std::string& dir, std::string_view name,
                                                   const render::AvatarLook& look) {
  auto avatar = render::Avatar::LoadNamed(dir, name, look);
  if (!avatar)
    return Error{avatar.error().file, avatar.error().line, "avatar body: " + avatar.error().reason};
  return std::make_unique<render::Avatar>(std::move(*avatar));
}

}  // namespace

Result<std::unique_ptr<KioskDisplay>> KioskDisplay::Open(const config::RenderConfig& config,
                                                         const config::ProgramConfig& program,
                                                         Drawing drawing) {
  if (config.sink == config::RenderSinkKind::kNone) return std::unique_ptr<KioskDisplay>();
  // The bodies first: a bad body file is reported before a display is taken.
  std::unique_ptr<render::Avatar> therapist, patient;
  if (config.figure == render::FigureStyle::kHuman) {
    auto t = OpenAvatar(config.bodies_dir, config.therapist_body,
                        render::TherapistLook(config.therapist_skin_tone));
    if (!t) return t.error();
    auto p = OpenAvatar(config.bodies_dir, program.patient_body,
                        render::PatientLook(program.patient_skin_tone));
    if (!p) return p.error();
    therapist = std::move(*t);
    patient = std::move(*p);
  }
  std::string sink_description;
  bool no_compositor = false;
  auto sink = OpenSink(config, &sink_description, &no_compositor);
  if (!sink && no_compositor) {
    // A kiosk started before (or without) its compositor: the session goes on unseen.
    std::fprintf(stderr, "vtherapistd: no display, the session goes on without a screen: %s\n",
                 sink.error().Message().c_str());
    return std::unique_ptr<KioskDisplay>();
  }
  if (!sink) return sink.error();
  render::RendererOptions options;
  options.width = config.width;
  options.height = config.height;
  options.samples = config.samples;
  options.context.backend = config.backend;
  // A Wayland window or the card's GBM surface is drawn into directly.
  options.context.window = (*sink)->window();
  std::unique_ptr<KioskDisplay> display(new KioskDisplay);
  if (drawing == Drawing::kOwnThread) {
    // Read by Mesa when the display thread makes its GL context, below.
    setenv("LP_NUM_THREADS", kRasterizerThreads, /*overwrite=*/0);
    auto thread = RenderThread::Start(options, std::move(*sink));
    if (!thread) return thread.error();
    display->thread_ = std::move(*thread);
    display->gl_description_ = display->thread_->description();
  } else {
    auto renderer = render::Renderer::TryCreate(options);
    if (!renderer) return Error{"", 0, "renderer: " + renderer.error().Message()};
    display->renderer_.emplace(std::move(*renderer));
    display->sink_ = std::move(*sink);
    display->gl_description_ =
        std::string(render::GlBackendName(display->renderer_->context().backend())) + ": " +
        display->renderer_->context().description();
  }
  display->layout_ = config.layout;
  display->aspect_ = static_cast<double>(config.width) / config.height;
  display->sink_description_ = std::move(sink_description);
  display->therapist_ = std::move(therapist);
  display->patient_ = std::move(patient);
  return display;
}

KioskDisplay::~KioskDisplay() {
  // What the display kept up with, for the journal and scripts/appliance-real-clock.
  if (!thread_) return;
  thread_->Drain();
  const auto shown = static_cast<long long>(thread_->frames_shown());
  const auto replaced = static_cast<long long>(thread_->scenes_replaced());
  thread_.reset();
  std::fprintf(stderr, "vtherapistd: display closed: %lld frames drawn, %lld scenes replaced\n",
               shown, replaced);
}

Status KioskDisplay::Show(render::Scene scene) {
  if (thread_) {
    thread_->Submit(std::move(scene));
    int64_t failed = 0;
    std::optional<Error> failure = thread_->TakeFailure(&failed);
    if (failure) return *failure;
    return {};
  }
  // The index advances even when a frame fails, so a PNG sequence's gaps show the lost frames.
  const int64_t index = inline_shown_++;
  return sink_->Present(*renderer_, scene, &image_, index);
}

int64_t KioskDisplay::frames_shown() const {
  return thread_ ? thread_->frames_shown() : inline_shown_;
}

int64_t KioskDisplay::scenes_replaced() const { return thread_ ? thread_->scenes_replaced() : 0; }

void KioskDisplay::Drain() const {
  if (thread_) thread_->Drain();
}

std::string KioskDisplay::Describe() const {
  return sink_description_ + ", " + gl_description_ + (thread_ ? ", own thread" : "");
}

}  // namespace vt::daemon
