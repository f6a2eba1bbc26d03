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
  if (figure.body) {
    for (const Eigen::Vector3d& point : figure.body->extremities) box.extend(point);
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

TextDrawable CentredLine(std::string_view text, double y, double height, bool bold, Rgba colour) {
  TextDrawable line;
  line.text = std::string(text);
  line.x = 0.5;
  line.y = y;
  line.height = height;
  line.bold = bold;
  line.colour = colour;
  line.align = TextDrawable::Align::kCentre;
  return line;
}

void TranslateFigure(const Eigen::Vector3d& offset, FigureDrawable* figure) {
  for (Eigen::Vector3d& joint : figure->joints) joint += offset;
  if (figure->body) {
    for (Eigen::Matrix<float, 3, 4>& bone : figure->body->bones) {
      bone.col(3) += offset.cast<float>();
    }
    for (Eigen::Vector3d& point : figure->body->extremities) point += offset;
  }
}

}  // namespace vt::render
