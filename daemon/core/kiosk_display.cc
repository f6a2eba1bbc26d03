#include "daemon/core/kiosk_display.h"

#include <filesystem>
#include <system_error>
#include <utility>

#include "render/gl_context.h"
#include "render/kms_sink.h"
#include "render/png_sink.h"

namespace vt::daemon {
namespace {

Result<std::unique_ptr<render::FrameSink>> OpenSink(const config::RenderConfig& config,
                                                    std::string* description) {
  if (config.sink == config::RenderSinkKind::kPng) {
    std::error_code ec;
    std::filesystem::create_directories(config.png_dir, ec);
    if (ec || !std::filesystem::is_directory(config.png_dir)) {
      return Error{
          config.png_dir, 0,
          "cannot create the PNG folder: " + (ec ? ec.message() : std::string("not a folder"))};
    }
    *description = "png " + config.png_dir;
    return std::unique_ptr<render::FrameSink>(
        std::make_unique<render::PngSink>(render::PngSink::Sequence(config.png_dir)));
  }
  render::KmsOptions options;
  options.device = config.kms_device;
  options.width = config.width;
  options.height = config.height;
  auto kms = render::KmsSink::TryOpen(options);
  if (!kms) return kms.error();
  *description =
      "kms " + std::to_string((*kms)->mode_width()) + "x" + std::to_string((*kms)->mode_height());
  return std::unique_ptr<render::FrameSink>(std::move(*kms));
}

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
                                                         const config::ProgramConfig& program) {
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
  auto sink = OpenSink(config, &sink_description);
  if (!sink) return sink.error();
  render::RendererOptions options;
  options.width = config.width;
  options.height = config.height;
  options.samples = config.samples;
  options.context.backend = config.backend;
  auto renderer = render::Renderer::TryCreate(options);
  if (!renderer) return Error{"", 0, "renderer: " + renderer.error().Message()};
  auto display = std::unique_ptr<KioskDisplay>(new KioskDisplay(
      std::move(*renderer), std::move(*sink), config.layout, std::move(sink_description)));
  display->therapist_ = std::move(therapist);
  display->patient_ = std::move(patient);
  return display;
}

KioskDisplay::KioskDisplay(render::Renderer renderer, std::unique_ptr<render::FrameSink> sink,
                           render::FigureLayout layout, std::string sink_description)
    : renderer_(std::move(renderer)),
      sink_(std::move(sink)),
      layout_(layout),
      sink_description_(std::move(sink_description)) {}

Status KioskDisplay::Show(const render::Scene& scene) {
  auto drawn = renderer_.Draw(scene, &image_);
  if (!drawn) return drawn.error();
  // The index advances even when the sink fails, so a PNG sequence's gaps show the lost frames.
  return sink_->Show(image_, next_index_++);
}

double KioskDisplay::aspect() const {
  return static_cast<double>(renderer_.width()) / renderer_.height();
}

std::string KioskDisplay::Describe() const {
  return sink_description_ + ", " +
         std::string(render::GlBackendName(renderer_.context().backend())) + ": " +
         renderer_.context().description();
}

}  // namespace vt::daemon
