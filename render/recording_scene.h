// The screen while a therapist records an exercise on the unit (issue #8): the demonstrator's
// live figure in therapist blue (they are the therapist being recorded), a large title
// ("Recording in 3", "Recording", "Exercise saved", "Not saved") and one line under it.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "render/avatar.h"
#include "render/scene.h"

namespace vt::render {

struct RecordingFrame {
  std::string_view title;
  std::string_view detail;
  // The demonstrator's tracked joints (all empty when nobody is seen: then text only).
  std::span<const std::string> joint_names;
  std::span<const Eigen::Vector3d> positions;
  std::span<const uint8_t> tracked;
  // The body to draw the demonstrator as (the therapist's avatar); null: capsules.
  Avatar* avatar = nullptr;
};

// Framed for `aspect` (width / height, > 0): the title at the top, the line at the bottom, the
// figure between them.
Scene BuildRecordingScene(const RecordingFrame& frame, double aspect = 16.0 / 9.0);

}  // namespace vt::render
