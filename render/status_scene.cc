#include "render/status_scene.h"

#include <string>

namespace vt::render {
namespace {

// A deeper text colour than kTextDark for the title: highest contrast on the light background.
constexpr Rgba kTitleInk{0.05f, 0.09f, 0.20f, 1.0f};
// The disconnected title's red and the score's blue, dark enough for 7:1 (WCAG AAA) on the
// background and the floor: the therapist's blue itself is only 4:1.
constexpr Rgba kAlarmRed{0.55f, 0.06f, 0.05f, 1.0f};
constexpr Rgba kScoreBlue{0.08f, 0.22f, 0.50f, 1.0f};
// The widest a line may be, fraction of the screen's width.
constexpr double kMaxWidth = 0.94;

TextDrawable Wrapped(TextDrawable line) {
  line.max_width = kMaxWidth;
  return line;
}

}  // namespace

Scene BuildStatusScene(StatusScreen screen, const StatusText& text) {
  Scene scene;
  scene.floor_height_m = 0.0;  // below the default camera (eye at 1 m): a calm horizon
  const Rgba title_colour = screen == StatusScreen::kSensorDisconnected ? kAlarmRed : kTitleInk;
  // Room for a title of two lines; the lines below start after it.
  scene.texts.push_back(
      Wrapped(CentredLine(text.title, kStatusTitleY, kStatusTitleHeight, true, title_colour)));
  double y = kStatusTitleY + 2 * kStatusTitleHeight + 0.02;
  if (screen == StatusScreen::kWellDone && !text.score.empty()) {
    scene.texts.push_back(CentredLine(text.score, y, kStatusTitleHeight, true, kScoreBlue));
    y += kStatusTitleHeight + 0.02;
  }
  scene.texts.push_back(
      Wrapped(CentredLine(text.hint, y, kStatusSubtitleHeight, false, kTextDark)));
  return scene;
}

}  // namespace vt::render
