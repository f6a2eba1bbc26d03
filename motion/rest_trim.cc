#include "motion/rest_trim.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "motion/smoothing.h"

namespace vt::motion {

FrameRange FindActiveRange(std::span<const Eigen::Vector3d> effector_path, double fps,
                           const RestTrimOptions& options) {
  const int n = static_cast<int>(effector_path.size());
  FrameRange all{0, n - 1};
  if (n < 3 || !(fps > 0)) return all;
  const std::vector<Eigen::Vector3d> path = MovingMean(effector_path, options.smoothing_window);
  const Eigen::Vector3d start = path.front();
  const Eigen::Vector3d end = path.back();
  double excursion = 0;
  for (const Eigen::Vector3d& p : path) excursion = std::max(excursion, (p - start).norm());
  const double threshold = std::max(options.still_m, options.still_fraction * excursion);

  int first = -1;
  for (int i = 0; i < n && first < 0; ++i) {
    if ((path[i] - start).norm() > threshold) first = i;
  }
  int last = -1;
  for (int i = n - 1; i >= 0 && last < 0; --i) {
    if ((path[i] - end).norm() > threshold) last = i;
  }
  if (first < 0 || last < 0 || last < first) return all;
  const int margin = static_cast<int>(std::lround(options.margin_s * fps));
  return FrameRange{std::max(0, first - margin), std::min(n - 1, last + margin)};
}

}  // namespace vt::motion
