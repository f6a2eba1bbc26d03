#include "render/camera.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "render/scene.h"

namespace vt::render {
namespace {

double DegToRad(double degrees) { return degrees * std::numbers::pi / 180.0; }

// The camera's orthonormal basis: forward (eye to target), right and true up.
struct CameraBasis {
  Eigen::Vector3d forward;
  Eigen::Vector3d right;
  Eigen::Vector3d up;
};

CameraBasis BasisOf(const Camera& camera) {
  CameraBasis basis;
  basis.forward = (camera.target - camera.eye).normalized();
  basis.right = basis.forward.cross(camera.up).normalized();
  basis.up = basis.right.cross(basis.forward);
  return basis;
}

}  // namespace

Eigen::Matrix4d Camera::View() const {
  const CameraBasis basis = BasisOf(*this);
  Eigen::Matrix4d view = Eigen::Matrix4d::Identity();
  view.block<1, 3>(0, 0) = basis.right.transpose();
  view.block<1, 3>(1, 0) = basis.up.transpose();
  view.block<1, 3>(2, 0) = -basis.forward.transpose();
  view(0, 3) = -basis.right.dot(eye);
  view(1, 3) = -basis.up.dot(eye);
  view(2, 3) = basis.forward.dot(eye);
  return view;
}

Eigen::Matrix4d Camera::Projection() const {
  const double focal = 1.0 / std::tan(DegToRad(vertical_fov_deg) / 2.0);
  Eigen::Matrix4d projection = Eigen::Matrix4d::Zero();
  projection(0, 0) = focal / aspect;
  projection(1, 1) = focal;
  projection(2, 2) = (far_m + near_m) / (near_m - far_m);
  projection(2, 3) = 2.0 * far_m * near_m / (near_m - far_m);
  projection(3, 2) = -1.0;
  return projection;
}

Eigen::Vector2d Camera::ProjectToScreen(const Eigen::Vector3d& point) const {
  // Straight from the camera's basis rather than through the matrices, so the two can be
  // checked against each other.
  const CameraBasis basis = BasisOf(*this);
  const Eigen::Vector3d relative = point - eye;
  const double depth = relative.dot(basis.forward);
  if (!(depth > 0.0)) return Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
  const double tan_half_fov = std::tan(DegToRad(vertical_fov_deg) / 2.0);
  const double ndc_x = relative.dot(basis.right) / (depth * tan_half_fov * aspect);
  const double ndc_y = relative.dot(basis.up) / (depth * tan_half_fov);
  return {(ndc_x + 1.0) / 2.0, (1.0 - ndc_y) / 2.0};
}

Camera FrameFigures(const std::vector<FigureDrawable>& figures, double aspect,
                    const FramingOptions& options) {
  Camera camera;
  camera.aspect = aspect;
  camera.vertical_fov_deg = options.vertical_fov_deg;
  const Eigen::AlignedBox3d box = FiguresBounds(figures);
  if (box.isEmpty()) return camera;

  // Looking along +z through the box's centre, the box's front face (nearest the eye) projects
  // largest; it fills the screen less the margins when its half-extent over its distance equals
  // the usable part of tan(fov / 2) in each direction.
  const Eigen::Vector3d centre = box.center();
  const Eigen::Vector3d half = box.sizes() / 2.0;
  const double usable = 1.0 - 2.0 * std::clamp(options.margin, 0.0, 0.49);
  const double tan_half_vertical = std::tan(DegToRad(options.vertical_fov_deg) / 2.0);
  const double tan_half_horizontal = tan_half_vertical * aspect;
  const double front_distance = std::max(
      {half.x() / (usable * tan_half_horizontal), half.y() / (usable * tan_half_vertical), 0.1});
  const double distance = front_distance + half.z();

  camera.target = centre;
  camera.eye = centre - distance * Eigen::Vector3d::UnitZ();
  camera.up = Eigen::Vector3d::UnitY();
  camera.near_m = std::min(0.1, front_distance / 2.0);
  // Far enough for the floor and background behind the figures.
  camera.far_m = distance + half.z() + 10.0;
  return camera;
}

}  // namespace vt::render
