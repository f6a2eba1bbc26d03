#include "render/recording_scene.h"

#include "render/camera.h"
#include "render/exercise_scene.h"
#include "render/figure_builder.h"
#include "render/status_scene.h"

namespace vt::render {
namespace {

// Room for the title above the figure and the line below it, as on the exercise screen.
constexpr double kFramingMargin = 0.16;
constexpr Rgba kTextPanel{1.0f, 1.0f, 1.0f, 0.75f};

TextDrawable Line(std::string_view text, double y, double height, bool bold) {
  TextDrawable line = CentredLine(text, y, height, bold);
  line.panel = kTextPanel;
  return line;
}

}  // namespace

Scene BuildRecordingScene(const RecordingFrame& frame, double aspect) {
  Scene scene;
  FigureDrawable figure =
      BuildFigureFromStream(frame.joint_names, frame.positions, frame.tracked, kTherapistBlue);
  if (!figure.joints.empty()) {
    if (frame.avatar != nullptr) {
      figure.body = frame.avatar->Pose(
          vision::KinectFrameOf(frame.joint_names, frame.positions, frame.tracked));
    }
    scene.figures.push_back(std::move(figure));
    scene.floor_height_m = FiguresBounds(scene.figures).min().y();
    FramingOptions framing;
    framing.margin = kFramingMargin;
    scene.camera = FrameFigures(scene.figures, aspect, framing);
  }
  scene.texts.push_back(Line(frame.title, 0.02, kStatusTitleHeight * 0.8, true));
  if (!frame.detail.empty()) scene.texts.push_back(Line(frame.detail, 0.9, kDetailHeight, false));
  return scene;
}

}  // namespace vt::render
