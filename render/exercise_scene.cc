#include "render/exercise_scene.h"

#include <algorithm>
#include <limits>

#include "render/camera.h"
#include "render/figure_builder.h"

namespace vt::render {
namespace {

// Free space around the figures, a fraction of the screen: the text bands sit in it.
constexpr double kFramingMargin = 0.13;
// Translucent white behind the text so it stays readable where it crosses a figure.
constexpr Rgba kTextPanel{1.0f, 1.0f, 1.0f, 0.75f};
// Over the therapist (superimposed) the patient is see-through, so both bodies read.
constexpr float kSuperimposedPatientAlpha = 0.6f;
// A highlight is this much larger than the joint's own sphere, metres.
constexpr double kHighlightPaddingM = 0.04;

// Index of `name` in `names` whose joint is tracked, or -1.
int FindTracked(std::span<const std::string> names, std::span<const uint8_t> tracked,
                std::string_view name) {
  for (size_t i = 0; i < names.size(); ++i) {
    if (names[i] == name && i < tracked.size() && tracked[i] != 0) return static_cast<int>(i);
  }
  return -1;
}

void AddText(std::string_view text, double x, double y, double height, bool bold,
             TextDrawable::Align align, Scene* scene, double max_width = 0) {
  if (text.empty()) return;
  TextDrawable drawable;
  drawable.text = std::string(text);
  drawable.x = x;
  drawable.y = y;
  drawable.height = height;
  drawable.bold = bold;
  drawable.align = align;
  drawable.panel = kTextPanel;
  drawable.max_width = max_width;
  scene->texts.push_back(std::move(drawable));
}

}  // namespace

Scene BuildExerciseScene(const ExerciseFrame& frame, double aspect) {
  Scene scene;
  FigureDrawable therapist =
      BuildFigure(*frame.therapist_skeleton, *frame.therapist_pose, kTherapistBlue);
  FigureDrawable patient = BuildFigureFromStream(frame.patient_joint_names, frame.patient_positions,
                                                 frame.patient_tracked, kPatientRed);
  if (frame.therapist_avatar != nullptr) {
    therapist.body = frame.therapist_avatar->Pose(*frame.therapist_skeleton, *frame.therapist_pose);
  }
  if (frame.patient_avatar != nullptr && !patient.joints.empty()) {
    patient.body = frame.patient_avatar->Pose(vision::KinectFrameOf(
        frame.patient_joint_names, frame.patient_positions, frame.patient_tracked));
  }
  const FigurePlacement placement = PlaceFigures(frame.layout, &therapist, &patient);
  if (frame.layout == FigureLayout::kSuperimposed) patient.colour.a = kSuperimposedPatientAlpha;
  const bool has_patient = !patient.joints.empty();

  // Highlights: on the patient's joint where tracked, else on the therapist's.
  for (const std::string& name : frame.violated_joints) {
    HighlightDrawable highlight;
    const int tracked = FindTracked(frame.patient_joint_names, frame.patient_tracked, name);
    if (tracked >= 0) {
      highlight.centre = frame.patient_positions[tracked] + placement.patient_offset;
    } else {
      const int joint = frame.therapist_skeleton->Find(name);
      if (joint < 0) continue;
      highlight.centre = frame.therapist_pose->positions[joint] + placement.therapist_offset;
    }
    // The joint's sphere is the nearest one of either figure to the centre.
    double radius = 0.05;
    double nearest = std::numeric_limits<double>::infinity();
    for (const FigureDrawable* figure : {&therapist, &patient}) {
      for (size_t i = 0; i < figure->joints.size(); ++i) {
        const double d = (figure->joints[i] - highlight.centre).norm();
        if (d < nearest) {
          nearest = d;
          radius = figure->joint_radius_m[i];
        }
      }
    }
    highlight.radius_m = radius + kHighlightPaddingM;
    scene.highlights.push_back(highlight);
  }

  // The arrow starts just outside the patient's joint and points where it should go.
  if (frame.arrow.has_value() && frame.arrow->direction.norm() > 1e-9) {
    const int tracked =
        FindTracked(frame.patient_joint_names, frame.patient_tracked, frame.arrow->joint);
    if (tracked >= 0) {
      ArrowDrawable arrow;
      arrow.direction = frame.arrow->direction.normalized();
      arrow.length_m = std::clamp(frame.arrow->magnitude_m, kMinArrowLengthM, kMaxArrowLengthM);
      arrow.from = frame.patient_positions[tracked] + placement.patient_offset +
                   arrow.direction * (0.05 + kHighlightPaddingM);
      scene.arrows.push_back(arrow);
    }
  }

  scene.figures.push_back(std::move(therapist));
  if (has_patient) scene.figures.push_back(std::move(patient));
  const Eigen::AlignedBox3d bounds = FiguresBounds(scene.figures);
  scene.floor_height_m = bounds.isEmpty() ? 0.0 : bounds.min().y();
  FramingOptions framing;
  framing.margin = kFramingMargin;
  scene.camera = FrameFigures(scene.figures, aspect, framing);

  // Top: the instruction (up to 0.20 on two lines). Bottom: the repetition count and the score
  // on one row, the detail under them (up to 0.95 on two lines).
  AddText(frame.instruction, 0.5, 0.02, kInstructionHeight, true, TextDrawable::Align::kCentre,
          &scene, kTextMaxWidth);
  AddText(frame.repetition, 0.03, 0.665, kInfoHeight, false, TextDrawable::Align::kLeft, &scene);
  AddText(frame.score, 0.97, 0.60, kScoreHeight, true, TextDrawable::Align::kRight, &scene);
  AddText(frame.score_detail, 0.5, 0.78, kDetailHeight, false, TextDrawable::Align::kCentre, &scene,
          kTextMaxWidth);
  return scene;
}

}  // namespace vt::render
