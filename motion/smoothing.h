// Moving-mean smoothing of trajectories (paper §4: "the trajectory is first smoothed through
// moving mean to reduce sensor noise").
#pragma once

#include <Eigen/Core>
#include <span>
#include <vector>

namespace vt::motion {

// Centred moving mean over `window` frames (odd; an even window is widened by one). At the
// ends the window is truncated to the frames that exist. `window` <= 1 returns a copy.
std::vector<Eigen::Vector3d> MovingMean(std::span<const Eigen::Vector3d> points, int window);

// Sum of the distances between consecutive points of points[first..last] (metres).
double PathLength(std::span<const Eigen::Vector3d> points, int first, int last);

}  // namespace vt::motion
