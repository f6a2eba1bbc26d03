// Temporal filtering of the depth tracker's joints: the One Euro filter (Casiez, Roussel and
// Vogel, "1 Euro Filter: A Simple Speed-based Low-pass Filter for Noisy Input in Interactive
// Systems", CHI 2012). A low-pass filter whose cutoff rises with the joint's speed: still joints
// lose their jitter, moving ones keep little lag.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace vt::vision {

struct OneEuroOptions {
  // Cutoff frequency at rest, Hz (> 0): lower removes more jitter of a still joint.
  double min_cutoff_hz = 2.5;
  // Cutoff increase per metre per second of joint speed (>= 0): higher follows fast moves with
  // less lag.
  double beta_per_m = 30.0;
  // Cutoff of the speed estimate itself, Hz (> 0); the paper's 1 Hz.
  double derivative_cutoff_hz = 1.0;
};

// Filters a fixed number of 3-D points (metres) sampled at increasing times. Owns its state;
// not thread-safe.
class OneEuroPointFilter {
 public:
  OneEuroPointFilter(int point_count, OneEuroOptions options = {});

  // Filters `points` (point_count entries) in place; `dt_s` (> 0) is the time since the previous
  // call. The first call after Reset passes the points through.
  void Filter(double dt_s, Eigen::Vector3d* points);

  // Forgets the history: the next call starts afresh.
  void Reset() { primed_ = false; }

 private:
  OneEuroOptions options_;
  bool primed_ = false;
  std::vector<Eigen::Vector3d> value_;
  std::vector<Eigen::Vector3d> speed_;
};

}  // namespace vt::vision
