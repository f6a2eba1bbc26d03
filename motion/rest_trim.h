// Trimming the rest around a recorded demonstration (issue #8, record by demonstration). A
// therapist who starts a recording stands still before moving and after finishing; the paper's
// phases (§4: init from the rest posture to the apex, return to rest) need the motion to start
// and end near rest, but a long still stretch only delays playback and dilutes the wait the
// prescription asks for. The trim keeps the motion plus a short margin of rest on each side.
#pragma once

#include <Eigen/Core>
#include <span>

namespace vt::motion {

struct RestTrimOptions {
  // The effector counts as moving once it is this far from its rest position, metres...
  double still_m = 0.03;
  // ...or this fraction of its largest excursion, whichever is larger (Kinect's wrist jitters by
  // a centimetre or two at rest, and a small exercise must not be cut into).
  double still_fraction = 0.1;
  // Rest kept before the first movement and after the last, seconds: the ease-in and ease-out
  // of the motion lie there.
  double margin_s = 0.3;
  // Moving-mean window of the path before thresholds are applied, frames (§4's smoothing).
  int smoothing_window = 5;
};

// Frames [first, last] of a recording, inclusive.
struct FrameRange {
  int first = 0;
  int last = -1;
  int count() const { return last - first + 1; }
};

// The frames of `effector_path` (the moving wrist's model-space position per frame, at `fps`)
// from the end of the rest before the movement to the start of the rest after it, widened by
// the margin. Rest positions are the path's first and last points. A path that never moves
// keeps every frame.
FrameRange FindActiveRange(std::span<const Eigen::Vector3d> effector_path, double fps,
                           const RestTrimOptions& options = {});

}  // namespace vt::motion
