// Blending local poses: what the player uses between phases (§4, Fig. 5) and the simulated
// patient uses to let a tired arm sag.
#pragma once

#include "motion/pose.h"

namespace vt::motion {

// 3x^2 - 2x^3 of x clamped to [0, 1]: an ease-in-out weight with zero slope at both ends.
double SmoothStep(double x);

// pose = `from` blended toward `pose` by `weight` (0: from, 1: pose unchanged): rotations
// slerped, translations lerped, joint by joint. Both poses hold the same joints.
void BlendFrom(const LocalPose& from, double weight, LocalPose* pose);

}  // namespace vt::motion
