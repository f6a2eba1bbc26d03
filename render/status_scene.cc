#include "render/status_scene.h"

#include <string>

namespace vt::render {
namespace {

// A deeper text colour than kTextDark for the title: highest contrast on the light background.
constexpr Rgba kTitleInk{0.05f, 0.09f, 0.20f, 1.0f};

std::string_view Subtitle(StatusScreen screen) {
  switch (screen) {
    case StatusScreen::kPressStart:
      return "Press the START button to begin your exercise";
    case StatusScreen::kStepIntoView:
      return "Stand about 2 m in front of the screen";
    case StatusScreen::kSensorDisconnected:
      return "Check the sensor cable. We will resume.";
    case StatusScreen::kWellDone:
      return "Your session is complete";
  }
  return {};
}

}  // namespace

std::string_view StatusTitle(StatusScreen screen) {
  switch (screen) {
    case StatusScreen::kPressStart:
      return "Press START";
    case StatusScreen::kStepIntoView:
      return "Step into view";
    case StatusScreen::kSensorDisconnected:
      return "Sensor disconnected";
    case StatusScreen::kWellDone:
      return "Well done!";
  }
  return {};
}

Scene BuildStatusScene(StatusScreen screen, std::string_view score) {
  Scene scene;
  scene.floor_height_m = 0.0;  // below the default camera (eye at 1 m): a calm horizon
  const Rgba title_colour =
      screen == StatusScreen::kSensorDisconnected ? Rgba{0.62f, 0.10f, 0.08f, 1.0f} : kTitleInk;
  scene.texts.push_back(CentredLine(StatusTitle(screen), 0.26, kStatusTitleHeight, true, title_colour));
  double y = 0.46;
  if (screen == StatusScreen::kWellDone && !score.empty()) {
    scene.texts.push_back(CentredLine(score, y, kStatusTitleHeight * 0.75, true, kTherapistBlue));
    y += kStatusTitleHeight * 0.75 + 0.04;
  }
  scene.texts.push_back(CentredLine(Subtitle(screen), y, kStatusSubtitleHeight, false, kTextDark));
  return scene;
}

}  // namespace vt::render
