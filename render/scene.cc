#include "render/scene.h"

#include <cstddef>

namespace vt::render {

Eigen::AlignedBox3d FigureBounds(const FigureDrawable& figure) {
  Eigen::AlignedBox3d box;  // empty
  for (size_t j = 0; j < figure.joints.size(); ++j) {
    const double radius = j < figure.joint_radius_m.size() ? figure.joint_radius_m[j] : 0.0;
    const Eigen::Vector3d extent = Eigen::Vector3d::Constant(radius);
    box.extend(figure.joints[j] - extent);
    box.extend(figure.joints[j] + extent);
  }
  return box;
}

Eigen::AlignedBox3d FiguresBounds(const std::vector<FigureDrawable>& figures) {
  Eigen::AlignedBox3d box;
  for (const FigureDrawable& figure : figures) {
    const Eigen::AlignedBox3d figure_box = FigureBounds(figure);
    if (!figure_box.isEmpty()) box.extend(figure_box);
  }
  return box;
}

void TranslateFigure(const Eigen::Vector3d& offset, FigureDrawable* figure) {
  for (Eigen::Vector3d& joint : figure->joints) joint += offset;
}

}  // namespace vt::render
