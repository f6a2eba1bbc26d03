// The camera a scene is seen through, and the framing that puts every figure on the screen.
//
// Conventions are OpenGL's, so the back ends can load the matrices as they are: a right-handed
// view space looking down its -z, clip-space depth in [-w, w]. Screen positions are normalised:
// (0, 0) the top-left corner, (1, 1) the bottom-right, y down.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace vt::render {

struct FigureDrawable;  // render/scene.h, which includes this header

// A perspective camera in the scene's frame (metres). The default looks along +z from the sensor
// at a person standing about 2.5 m in front of it.
struct Camera {
  Eigen::Vector3d eye{0.0, 1.0, 0.0};
  Eigen::Vector3d target{0.0, 1.0, 2.5};
  // Roughly up on the screen; need not be perpendicular to the view direction, must not be
  // parallel to it.
  Eigen::Vector3d up = Eigen::Vector3d::UnitY();
  // Vertical field of view, degrees, in (0, 180).
  double vertical_fov_deg = 40.0;
  // Width over height of the viewport, > 0 (16:9 is 1.777...).
  double aspect = 16.0 / 9.0;
  // Near and far clipping distances along the view direction, metres, 0 < near_m < far_m.
  double near_m = 0.1;
  double far_m = 20.0;

  // World to view space (the classic lookAt): the eye at the origin looking down -z, up along +y.
  Eigen::Matrix4d View() const;
  // View to clip space (the classic perspective matrix; normalised depth -1 at near, +1 at far).
  Eigen::Matrix4d Projection() const;
  // Where `point` (world, metres) lands on the screen: (0, 0) top-left, (1, 1) bottom-right,
  // outside [0, 1] when off screen. NaN for a point on or behind the eye's plane.
  Eigen::Vector2d ProjectToScreen(const Eigen::Vector3d& point) const;
};

// How FrameFigures frames the figures.
struct FramingOptions {
  // Free space kept on each side of the screen, as a fraction of its width or height, [0, 0.5).
  double margin = 0.05;
  double vertical_fov_deg = 40.0;
};

// A camera looking at `figures` from the front, as the kiosk's camera where the sensor is: along
// +z with y up, so figures in the sensor frame face it and +x (the sensor's left) is on the
// screen's left. It aims at the centre of the figures' bounding box (joint spheres included) and
// stands back just far enough for the whole box to lie within `margin` of every screen edge at
// `aspect` (width / height, > 0), whatever the figures' size. No joints: the default Camera with
// that aspect.
Camera FrameFigures(const std::vector<FigureDrawable>& figures, double aspect,
                    const FramingOptions& options = {});

}  // namespace vt::render
