// Linear resampling of a clip to a constant frame rate (paper §3.1: constraint detection works
// on "the motion frames re-sampled linearly with constant frame rate").
#pragma once

#include <span>

#include "motion/clip.h"

namespace vt::motion {

// Resamples `clip`, whose frame i was captured at `frame_times[i]` seconds (strictly
// increasing, one per frame), to `fps` frames per second from frame_times[0] to
// frame_times.back(): translations lerped, rotations slerped. Irregular capture (dropped
// frames) becomes a constant-rate clip.
Clip ResampleAtTimes(const Clip& clip, std::span<const double> frame_times, double fps);

// Resamples a constant-rate clip to another rate `fps` (> 0) over the same duration.
Clip Resample(const Clip& clip, double fps);

}  // namespace vt::motion
