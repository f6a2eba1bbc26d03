// The kiosk's status screens: what it shows when no exercise is running.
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

// The big line of `screen` ("Press START", "Step into view", "Sensor disconnected",
// "Well done!").
std::string_view StatusTitle(StatusScreen screen);

// Title and subtitle heights, fractions of the screen height: very large type for 2 m.
inline constexpr double kStatusTitleHeight = 0.14;
inline constexpr double kStatusSubtitleHeight = 0.07;

// The scene of `screen`: calm background, floor, the title and a one-line explanation. For
// kWellDone `score` ("Score 87") is shown under the title; ignored otherwise.
Scene BuildStatusScene(StatusScreen screen, std::string_view score = {});

}  // namespace vt::render
