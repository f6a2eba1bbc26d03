#include "motion/resample.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace vt::motion {

Clip ResampleAtTimes(const Clip& clip, std::span<const double> frame_times, double fps) {
  const double start = frame_times.front();
  const double span = frame_times.back() - start;
  // The epsilon keeps a last frame that falls exactly on the end despite rounding.
  const int frames = static_cast<int>(std::floor(span * fps + 1e-6)) + 1;
  Clip out(clip.joint_count(), fps, frames);
  int k = 0;  // frame_times[k] <= t < frame_times[k + 1]
  const int last = static_cast<int>(frame_times.size()) - 1;
  for (int f = 0; f < frames; ++f) {
    const double t = start + f / fps;
    while (k + 1 < last && frame_times[k + 1] <= t) ++k;
    const int k1 = std::min(k + 1, last);
    const double dt = frame_times[k1] - frame_times[k];
    const double alpha = dt > 0 ? std::clamp((t - frame_times[k]) / dt, 0.0, 1.0) : 0.0;
    for (int j = 0; j < clip.joint_count(); ++j) {
      out.translation(f, j) =
          (1 - alpha) * clip.translation(k, j) + alpha * clip.translation(k1, j);
      out.rotation(f, j) = clip.rotation(k, j).slerp(alpha, clip.rotation(k1, j));
    }
  }
  return out;
}

Clip Resample(const Clip& clip, double fps) {
  std::vector<double> times(clip.frame_count());
  for (int f = 0; f < clip.frame_count(); ++f) times[f] = f / clip.fps();
  return ResampleAtTimes(clip, times, fps);
}

}  // namespace vt::motion
