#include "vision/depth_joint_filter.h"

#include <algorithm>
#include <cmath>

namespace vt::vision {
namespace {

// The smoothing factor of an exponential filter of cutoff `cutoff_hz` at step `dt_s` (§3 of the
// paper: alpha = 1 / (1 + tau / Te), tau = 1 / (2 pi fc)).
double Alpha(double cutoff_hz, double dt_s) {
  const double tau = 1.0 / (2.0 * M_PI * cutoff_hz);
  return 1.0 / (1.0 + tau / dt_s);
}

}  // namespace

OneEuroPointFilter::OneEuroPointFilter(int point_count, OneEuroOptions options)
    : options_(options),
      value_(static_cast<size_t>(std::max(point_count, 0))),
      speed_(value_.size(), Eigen::Vector3d::Zero()) {}

void OneEuroPointFilter::Filter(double dt_s, Eigen::Vector3d* points) {
  if (!primed_ || !(dt_s > 0.0)) {
    for (size_t i = 0; i < value_.size(); ++i) {
      value_[i] = points[i];
      speed_[i].setZero();
    }
    primed_ = true;
    return;
  }
  const double speed_alpha = Alpha(options_.derivative_cutoff_hz, dt_s);
  for (size_t i = 0; i < value_.size(); ++i) {
    const Eigen::Vector3d raw_speed = (points[i] - value_[i]) / dt_s;
    speed_[i] += speed_alpha * (raw_speed - speed_[i]);
    // One cutoff for the point (not per axis), so a move keeps its direction.
    const double cutoff = options_.min_cutoff_hz + options_.beta_per_m * speed_[i].norm();
    value_[i] += Alpha(cutoff, dt_s) * (points[i] - value_[i]);
    points[i] = value_[i];
  }
}

}  // namespace vt::vision
