#include "motion/smoothing.h"

#include <algorithm>

namespace vt::motion {

std::vector<Eigen::Vector3d> MovingMean(std::span<const Eigen::Vector3d> points, int window) {
  std::vector<Eigen::Vector3d> out(points.begin(), points.end());
  if (window <= 1 || points.empty()) return out;
  const int half = window / 2;
  const int n = static_cast<int>(points.size());
  for (int i = 0; i < n; ++i) {
    const int first = std::max(0, i - half), last = std::min(n - 1, i + half);
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (int k = first; k <= last; ++k) sum += points[k];
    out[i] = sum / (last - first + 1);
  }
  return out;
}

double PathLength(std::span<const Eigen::Vector3d> points, int first, int last) {
  double length = 0;
  for (int i = first + 1; i <= last; ++i) length += (points[i] - points[i - 1]).norm();
  return length;
}

}  // namespace vt::motion
