// Apex detection and segmentation into init, hold and return phases (paper §4).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <span>
#include <string>

namespace vt::motion {

struct ApexDetectionOptions {
  // Moving-mean window, frames (§4: "smoothed through moving mean").
  int smoothing_window = 5;
  // d_t (§4): 5 cm. The initial (and final) stationary part is skipped until the wrist is this
  // far from where it started (ended), and an apex is confirmed when the following k frames stay
  // within it.
  double stationary_distance_m = 0.05;
  // §4: "a threshold of 75 degrees ... has worked well in all our examples".
  double apex_angle_deg = 75.0;
  // k (§4), as a duration so it does not depend on the frame rate: frames = round(s * fps), >= 1.
  // 0.07 s (2 frames at 30 Hz) confirms the quick turn of a repetition without a hold, which
  // longer windows reject (tuned on the real recordings in shared/data).
  double confirm_s = 0.07;
  // The apices are "the points of maximum amplitude" (§3.3): a turn nearer the start (for apex
  // 1; the end, for apex 2) than this fraction of the wrist's largest distance from it is a
  // wobble on the way, not an apex.
  double min_apex_fraction = 0.5;
  // The incoming and outgoing directions at a frame are taken to the nearest frames before and
  // after it that lie at least this far away (metres). §4 uses consecutive frames; on 30 Hz
  // Kinect data a human arm reverses over several frames with no single per-frame step turning
  // by 75 degrees (7 of 69 real single-repetition recordings had an apex that way), while steps
  // spanning several centimetres show the reversal clearly: 3-5 cm finds 66 of 69, 8 cm all 67
  // that return (the other two stop before the arm comes back). Where no such frame exists,
  // the direction is a null vector: a stationary pose, skipped (§4).
  double direction_span_m = 0.08;
};

struct ApexDetection {
  // True when apex 1 was found: the motion can be parameterized.
  bool found = false;
  // Why not, when !found.
  std::string reason;
  // Frame indices of apex 1 and apex 2 (a1 <= a2), 0-based.
  int apex1 = 0;
  int apex2 = 0;
  // Phases as [first, last] frame ranges: init [0, a1], hold [a1, a2] when a2 > a1, return
  // [a2, n-1].
  bool has_hold() const { return apex2 > apex1; }
};

// Finds the apices of the end-effector trajectory `wrist` (model space, metres, one point per
// frame at `fps` frames per second). The forward search from the first frame finds apex 1 as
// the first sharp turn (angle between incoming and outgoing step > apex_angle_deg) after the
// initial stationary part, confirmed when the next k frames stay within d_t of it; the backward
// search from the last frame finds apex 2 the same way, never passing apex 1.
ApexDetection DetectApices(std::span<const Eigen::Vector3d> wrist, double fps,
                           const ApexDetectionOptions& options = {});

}  // namespace vt::motion
