// The kiosk's status screens: what it shows when no exercise is running. The words are the
// caller's, in the patient's language (config/message_catalogue.h).
#pragma once

#include <string_view>

#include "render/scene.h"

namespace vt::render {

enum class StatusScreen {
  kPressStart,          // idle: waiting for the patient's START button
  kStepIntoView,        // started, but no one is tracked
  kSensorDisconnected,  // the depth sensor is gone; the unit retries by itself
  kWellDone,            // the session is over; shows the score
};

// What a status screen says: the big title ("Press START"), the line under it ("Press the START
// button to begin your exercise") and, for kWellDone, the score ("Score 87"; may be empty).
struct StatusText {
  std::string_view title;
  std::string_view hint;
  std::string_view score;
};

// Line heights, fractions of the screen height: very large type for 2-3 m (capitals 8.8 % of the
// screen's height for the title and the score, 5.6 % for the line under them). A title or line
// too wide for the screen takes a second line.
inline constexpr double kStatusTitleHeight = 0.14;
inline constexpr double kStatusSubtitleHeight = 0.09;
// Where the title's first line starts, fraction of the screen height.
inline constexpr double kStatusTitleY = 0.26;

// The scene of `screen`: calm background, floor, the title and a one-line explanation. For
// kWellDone the score is shown under the title; ignored otherwise.
Scene BuildStatusScene(StatusScreen screen, const StatusText& text);

}  // namespace vt::render
