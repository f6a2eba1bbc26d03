// The kiosk display: frames shown on a monitor through DRM/KMS dumb buffers (libdrm), with no
// display server. Two buffers are flipped on vertical blank so a frame never tears.
//
// The frame is copied into the display mode centred (cropped or letter-boxed when the mode's
// size differs); no scaling. Needs a DRM device the process may open (the service's group) and
// DRM master (no other compositor on the card).
#pragma once

#include <memory>
#include <string>

#include "render/frame_sink.h"

namespace vt::render {

struct KmsOptions {
  // The DRM card, or empty for the first of /dev/dri/card0..card7 that has a connected output.
  std::string device;
  // Preferred mode size; the connector's preferred mode when none matches.
  int width = 1280;
  int height = 720;
};

class KmsSink final : public FrameSink {
 public:
  // Opens the card, picks a connected connector, its CRTC and mode, makes two dumb buffers and
  // shows the first. The error names the device and the DRM call that failed (e.g. "no DRM
  // device: /dev/dri/card0: No such file or directory").
  static Result<std::unique_ptr<KmsSink>> TryOpen(const KmsOptions& options = {});
  // As TryOpen, throwing std::runtime_error (for start-up).
  static std::unique_ptr<KmsSink> Open(const KmsOptions& options = {});

  ~KmsSink() override;
  KmsSink(const KmsSink&) = delete;
  KmsSink& operator=(const KmsSink&) = delete;

  // Copies `frame` into the back buffer and flips to it (waiting for the previous flip first).
  Status Show(const Image& frame, int64_t index) override;
  std::string_view name() const override { return "kms"; }
  // The display mode in use, pixels.
  int mode_width() const;
  int mode_height() const;

  // The card's handles; defined in kms_sink.cc.
  struct State;

 private:
  explicit KmsSink(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

}  // namespace vt::render
