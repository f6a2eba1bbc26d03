#include "render/layout.h"

#include <cstddef>

namespace vt::render {
namespace {

// The point a figure is aligned by: its pelvis, or the mean of its joints.
Eigen::Vector3d AnchorOf(const FigureDrawable& figure, bool use_pelvis) {
  if (use_pelvis) return figure.joints[static_cast<size_t>(figure.pelvis)];
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& joint : figure.joints) sum += joint;
  return sum / static_cast<double>(figure.joints.size());
}

bool HasPelvis(const FigureDrawable& figure) {
  return figure.pelvis >= 0 && figure.pelvis < static_cast<int>(figure.joints.size());
}

}  // namespace

FigurePlacement PlaceFigures(FigureLayout layout, FigureDrawable* therapist,
                             FigureDrawable* patient) {
  FigurePlacement placement;
  if (therapist->joints.empty() || patient->joints.empty()) return placement;

  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  switch (layout) {
    case FigureLayout::kSideBySide: {
      const Eigen::AlignedBox3d therapist_box = FigureBounds(*therapist);
      const Eigen::AlignedBox3d patient_box = FigureBounds(*patient);
      // Screen right is -x: the patient's largest x goes the gap below the therapist's smallest.
      offset.x() = (therapist_box.min().x() - kSideBySideGapM) - patient_box.max().x();
      offset.y() = therapist_box.min().y() - patient_box.min().y();
      offset.z() = therapist_box.center().z() - patient_box.center().z();
      break;
    }
    case FigureLayout::kSuperimposed: {
      const bool use_pelvis = HasPelvis(*therapist) && HasPelvis(*patient);
      offset = AnchorOf(*therapist, use_pelvis) - AnchorOf(*patient, use_pelvis);
      break;
    }
  }
  TranslateFigure(offset, patient);
  placement.patient_offset = offset;
  return placement;
}

}  // namespace vt::render
