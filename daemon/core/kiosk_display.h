// The kiosk's screen in the service: the renderer (render/renderer.h), the configured frame
// sink (PNG files or the display through DRM/KMS) and the avatars the therapist and the patient
// are drawn as (render/avatar.h), fed one scene per rendered tick. Opening may
// fail (no GL, no display: the service does not start); showing a frame never throws, and a
// failed frame is reported and the next one tried, so the session goes on.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "base/result.h"
#include "config/daemon_config.h"
#include "render/avatar.h"
#include "render/frame_sink.h"
#include "render/image.h"
#include "render/layout.h"
#include "render/renderer.h"
#include "render/scene.h"

namespace vt::daemon {

class KioskDisplay {
 public:
  // The renderer and sink of `config`, with the therapist's avatar of `config` and the
  // patient's of `program` (none for figure "capsules"); null for sink "none". The error names
  // the GL back end, the DRM device, the PNG folder or the body file that failed.
  static Result<std::unique_ptr<KioskDisplay>> Open(const config::RenderConfig& config,
                                                    const config::ProgramConfig& program);

  // Draws `scene` and hands it to the sink as the next frame.
  Status Show(const render::Scene& scene);

  double aspect() const;
  render::FigureLayout layout() const { return layout_; }
  // "png /var/lib/vtherapist/png, osmesa: llvmpipe (...)" for the log.
  std::string Describe() const;
  int64_t frames_shown() const { return next_index_; }
  // The last frame drawn (for tests).
  const render::Image& last_frame() const { return image_; }
  // The avatars to pose into the scenes; null when the figures are capsules.
  render::Avatar* therapist_avatar() { return therapist_.get(); }
  render::Avatar* patient_avatar() { return patient_.get(); }

 private:
  KioskDisplay(render::Renderer renderer, std::unique_ptr<render::FrameSink> sink,
               render::FigureLayout layout, std::string sink_description);

  render::Renderer renderer_;
  std::unique_ptr<render::FrameSink> sink_;
  render::FigureLayout layout_;
  std::string sink_description_;
  render::Image image_;
  int64_t next_index_ = 0;
  std::unique_ptr<render::Avatar> therapist_;
  std::unique_ptr<render::Avatar> patient_;
};

}  // namespace vt::daemon
