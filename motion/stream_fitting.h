// Fitting tracked joint positions to a skeleton: how a demonstration recorded by the depth
// sensor becomes a clip the therapist character can play.
//
// The skeleton is built from the stream's own joints (Kinect v2 topology, DESIGN.md), with bone
// lengths the median over frames. Every bone gets a joint of its own that points it along the
// observed bone each frame; where one joint has several children (the upper spine carries the
// neck and both collar bones) zero-length collar joints (ClavicleLeft, ClavicleRight) are
// inserted so the collar bones follow the shoulders too. The twist about each bone, which
// positions cannot observe directly, comes from the body: the torso's from the shoulder and hip
// lines, the upper arm's from the elbow's bend plane where the elbow is bent, carried smoothly
// (parallel transport) where it is straight; the forearm turns about the elbow's hinge axis.
// Untracked frames are filled by interpolation in time before fitting.
//
// Rest pose: a T-pose facing +z with y up and the person's left along +x, as BVH tools expect.
#pragma once

#include <string>
#include <vector>

#include "base/result.h"
#include "motion/clip.h"
#include "motion/skeleton.h"
#include "motion/skeleton_stream.h"

namespace vt::motion {

struct StreamFitOptions {
  // Elbow bend (degrees) below which the upper arm's twist is carried from neighbouring frames
  // rather than read from the bend plane, and above which it is read fully; blended in between.
  double straight_elbow_deg = 10.0;
  double bent_elbow_deg = 30.0;
};

// A fitted stream: one clip frame per stream frame.
struct FittedStream {
  Skeleton skeleton;
  // Frame f is the stream's frame f; fps is the stream's nominal rate.
  Clip clip;
  // The stream's time of each clip frame, seconds (irregular where the sensor dropped frames).
  std::vector<double> frame_times;
  // For each skeleton joint, its stream column, or -1 for an inserted collar joint.
  std::vector<int> stream_joint;
  // The stream after gap filling: every joint tracked in every frame.
  SkeletonStream filled;
};

// Fits `stream` (Kinect v2 joint names) to a skeleton. Errors: no frames; no torso joint
// (SpineBase, SpineMid, SpineShoulder or Neck) tracked in any frame.
Result<FittedStream> FitSkeletonToStream(const SkeletonStream& stream,
                                         const StreamFitOptions& options = {});

// `stream` with every untracked joint position filled by linear interpolation in time between
// the nearest tracked frames (held at the ends). Joints never tracked stay untracked.
SkeletonStream FillUntrackedJoints(const SkeletonStream& stream);

}  // namespace vt::motion
