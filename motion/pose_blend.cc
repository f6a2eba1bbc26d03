#include "motion/pose_blend.h"

#include <algorithm>

namespace vt::motion {

double SmoothStep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3 - 2 * x);
}

void BlendFrom(const LocalPose& from, double weight, LocalPose* pose) {
  if (weight >= 1.0) return;
  for (size_t j = 0; j < pose->rotations.size(); ++j) {
    pose->rotations[j] = from.rotations[j].slerp(weight, pose->rotations[j]);
    pose->translations[j] = (1 - weight) * from.translations[j] + weight * pose->translations[j];
  }
}

}  // namespace vt::motion
