// The scene description: WHAT one kiosk frame shows, as plain data with no GL in it.
//
// The picture (paper Fig. 6): the blue virtual therapist demonstrating, the patient's tracked red
// figure beside or superimposed on it, arrows giving the direction of correction, a highlighted
// joint that violates a constraint, and text (instruction, "repetition 3 of 10", score). Scene
// builders fill it in; the GL back ends only draw it. Positions are metres in the sensor frame
// (DESIGN.md: x to the sensor's left, y up, z from the sensor toward the person).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "render/avatar_mesh.h"
#include "render/camera.h"

namespace vt::render {

// A colour, each channel in [0, 1], straight (not premultiplied) alpha; a = 1 is opaque.
struct Rgba {
  float r = 0.0f;
  float g = 0.0f;
  float b = 0.0f;
  float a = 1.0f;
};

// The virtual therapist's figure (paper Fig. 6: the blue character).
inline constexpr Rgba kTherapistBlue{0.20f, 0.45f, 0.85f, 1.0f};
// The patient's tracked figure (paper Fig. 6: the red character).
inline constexpr Rgba kPatientRed{0.85f, 0.22f, 0.20f, 1.0f};
// A calm, light blue-grey behind everything.
inline constexpr Rgba kCalmBackground{0.92f, 0.94f, 0.96f, 1.0f};
// The floor plane, a little darker than the background.
inline constexpr Rgba kFloorGrey{0.80f, 0.83f, 0.86f, 1.0f};
// Arrows giving the direction of correction.
inline constexpr Rgba kCorrectionGreen{0.15f, 0.70f, 0.30f, 1.0f};
// The highlight on a joint that violates a constraint: amber, translucent so the joint shows.
inline constexpr Rgba kViolationAmber{1.00f, 0.70f, 0.05f, 0.6f};
// Text on the light background.
inline constexpr Rgba kTextDark{0.12f, 0.14f, 0.18f, 1.0f};

// A skinned human body posed for one frame (render/avatar.h makes it): the mesh, where each of
// its joints moves the bind pose to, and the colour of each region.
struct BodyDrawable {
  std::shared_ptr<const AvatarMesh> mesh;
  // Per mesh joint: the world-from-bind skinning transform (metres, rows of a 3x4 matrix).
  std::vector<Eigen::Matrix<float, 3, 4>> bones;
  // Colour of each AvatarRegion; the figure's alpha multiplies these.
  std::array<Rgba, kAvatarRegionCount> palette{};
  // Posed skin points that reach past the joints (fingertips, the crown, toes and heels), so the
  // figure's bounds hold the whole body: a raised hand stays clear of the text above it.
  std::vector<Eigen::Vector3d> extremities;
};

// A figure drawn as spheres at its joints and capsules along its bones, each capsule tapering from
// one end joint's radius to the other's. Only the joints worth drawing are listed (no zero-length
// collar joints, no untracked joints), so indices are the figure's own, not a skeleton's.
struct FigureDrawable {
  // Joint centres, metres.
  std::vector<Eigen::Vector3d> joints;
  // Bones as pairs of indices into `joints` (parent first).
  std::vector<std::pair<int, int>> bones;
  Rgba colour = kTherapistBlue;
  // Sphere radius at each joint, metres (> 0), one per joint.
  std::vector<double> joint_radius_m;
  // Index into `joints` of the pelvis (the figure's root), or -1 when it is not known or not
  // tracked. Layouts align figures by it.
  int pelvis = -1;
  // When set, the figure is drawn as this human body instead of its spheres and capsules; the
  // joints still frame it, place it and carry its arrows and highlights. colour.a applies.
  std::optional<BodyDrawable> body;
};

// An arrow from `from` along `direction` (a unit vector) for `length_m` metres: the direction in
// which the patient should move a joint.
struct ArrowDrawable {
  Eigen::Vector3d from = Eigen::Vector3d::Zero();
  Eigen::Vector3d direction = Eigen::Vector3d::UnitY();
  double length_m = 0.2;
  Rgba colour = kCorrectionGreen;
};

// A translucent sphere around a joint that violates a constraint.
struct HighlightDrawable {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double radius_m = 0.08;
  Rgba colour = kViolationAmber;
};

// A line of text on the screen (or a few, see max_width), drawn over the 3D scene.
struct TextDrawable {
  // Which point of the text (x, y) names: its left end, its middle or its right end; y is always
  // the top of the line.
  enum class Align { kLeft, kCentre, kRight };

  std::string text;  // UTF-8
  // Anchor in normalised screen coordinates, [0, 1] each, from the top-left corner, y down.
  double x = 0.5;
  double y = 0.05;
  // Line height as a fraction of the screen's height, (0, 1].
  double height = 0.05;
  Rgba colour = kTextDark;
  Align align = Align::kCentre;
  // DejaVu Sans Bold rather than Regular (headings, the score).
  bool bold = false;
  // A rectangle drawn behind the line, a little larger than it, so the text stays readable over
  // the figures; alpha 0 (the default) draws none.
  Rgba panel{1.0f, 1.0f, 1.0f, 0.0f};
  // The widest a line may be, fraction of the screen's width, (0, 1]: a longer text breaks at
  // its spaces into further lines below (a translation may be half as long again as English).
  // 0: one line, however long.
  double max_width = 0.0;
};

// Everything one frame shows.
struct Scene {
  Rgba background = kCalmBackground;
  // Height of the floor plane (y, metres) the figures stand on.
  double floor_height_m = 0.0;
  std::vector<FigureDrawable> figures;
  std::vector<ArrowDrawable> arrows;
  std::vector<HighlightDrawable> highlights;
  std::vector<TextDrawable> texts;
  Camera camera;
};

// The axis-aligned box holding every joint sphere of `figure` (and so every bone, whose capsules
// lie inside the spheres' hull), metres. Empty (isEmpty()) for a figure without joints.
Eigen::AlignedBox3d FigureBounds(const FigureDrawable& figure);

// The box holding every figure of `figures`; empty when none has a joint.
Eigen::AlignedBox3d FiguresBounds(const std::vector<FigureDrawable>& figures);

// Moves every joint of `figure`, and its body, by `offset` (metres).
void TranslateFigure(const Eigen::Vector3d& offset, FigureDrawable* figure);

// A line of `text` centred across the screen, its top at `y` (fraction of the screen height),
// `height` high (the status and recording screens' titles and lines).
TextDrawable CentredLine(std::string_view text, double y, double height, bool bold,
                         Rgba colour = kTextDark);

}  // namespace vt::render
