// Where the therapist's and the patient's figures stand relative to each other on the screen.
#pragma once

#include <Eigen/Core>

#include "render/render_options.h"
#include "render/scene.h"

namespace vt::render {

// The gap between the two figures' bounding boxes in the side-by-side layout, metres.
inline constexpr double kSideBySideGapM = 0.3;

// What PlaceFigures did: the translation (metres) it added to each figure, so that arrows and
// highlights attached to a figure can be moved with it.
struct FigurePlacement {
  Eigen::Vector3d therapist_offset = Eigen::Vector3d::Zero();
  Eigen::Vector3d patient_offset = Eigen::Vector3d::Zero();
};

// Moves the patient's figure relative to the therapist's, which stays where it is.
// kSideBySide: the patient's bounding box kSideBySideGapM to the screen's right of the
// therapist's (the sensor frame's -x, for the camera of FrameFigures), at the same depth, its
// lowest point on the therapist's (the same floor). kSuperimposed: the patient's pelvis on the
// therapist's, or the mean of its joints on theirs where either pelvis is unknown. A figure
// without joints is not moved.
FigurePlacement PlaceFigures(FigureLayout layout, FigureDrawable* therapist,
                             FigureDrawable* patient);

}  // namespace vt::render
