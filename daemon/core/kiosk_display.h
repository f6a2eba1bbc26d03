// The kiosk's screen in the service: the renderer (render/renderer.h), the configured frame
// sink (PNG files, the display through DRM/KMS, a window under a Wayland compositor) and the
// avatars the therapist and the patient are drawn as (render/avatar.h), fed one scene per
// rendered tick. Opening may fail (no GL, no display: the service does not start), except that
// a Wayland compositor that is not there is one log line and no screen; showing a frame never
// throws, and a failed frame is reported and the next one tried, so the session goes on.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "base/result.h"
#include "config/daemon_config.h"
#include "daemon/core/render_thread.h"
#include "render/avatar.h"
#include "render/frame_sink.h"
#include "render/image.h"
#include "render/layout.h"
#include "render/renderer.h"
#include "render/scene.h"

namespace vt::daemon {

class KioskDisplay {
 public:
  // Where frames are drawn: on the caller's thread (the virtual clock, so that every run is the
  // same), or on a thread of the display's own (the real clock; daemon/core/render_thread.h).
  enum class Drawing { kInline, kOwnThread };

  // The renderer and sink of `config`, with the therapist's avatar of `config` and the
  // patient's of `program` (none for figure "capsules"); null for sink "none", and for sink
  // "wayland" when no compositor answers (said on stderr). The error names the GL back end, the
  // DRM device, the Wayland socket, the PNG folder or the body file that failed.
  static Result<std::unique_ptr<KioskDisplay>> Open(const config::RenderConfig& config,
                                                    const config::ProgramConfig& program,
                                                    Drawing drawing = Drawing::kInline);
  ~KioskDisplay();

  // Draws `scene` and hands it to the sink as the next frame; on its own thread, hands the
  // scene over (replacing one not drawn yet) and returns at once with the error of a frame that
  // failed since the last call, if any.
  Status Show(render::Scene scene);

  double aspect() const { return aspect_; }
  render::FigureLayout layout() const { return layout_; }
  // "png /var/lib/vtherapist/png, osmesa: llvmpipe (...)" for the log.
  std::string Describe() const;
  // Frames drawn and handed to the sink so far; scenes replaced before they were drawn.
  int64_t frames_shown() const;
  int64_t scenes_replaced() const;
  // Waits until every scene handed over so far is drawn or replaced (tests, shutdown).
  void Drain() const;
  // The avatars to pose into the scenes (on the loop's thread); null when the figures are
  // capsules.
  render::Avatar* therapist_avatar() { return therapist_.get(); }
  render::Avatar* patient_avatar() { return patient_.get(); }

 private:
  KioskDisplay() = default;

  // Inline drawing. The sink is declared first so that it outlives the renderer: a Wayland
  // window must outlive the EGL surface made on it.
  std::unique_ptr<render::FrameSink> sink_;
  std::optional<render::Renderer> renderer_;
  render::Image image_;
  int64_t inline_shown_ = 0;
  // Drawing on the display's own thread.
  std::unique_ptr<RenderThread> thread_;

  render::FigureLayout layout_ = render::FigureLayout::kSideBySide;
  double aspect_ = 16.0 / 9.0;
  std::string sink_description_;
  std::string gl_description_;
  std::unique_ptr<render::Avatar> therapist_;
  std::unique_ptr<render::Avatar> patient_;
};

}  // namespace vt::daemon
