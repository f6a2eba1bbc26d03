#include "motion/skeleton_stream.h"

#include <algorithm>
#include <charconv>

namespace vt::motion {

int SkeletonStream::JointIndex(std::string_view name) const {
  for (int j = 0; j < joint_count(); ++j) {
    if (joint_names[j] == name) return j;
  }
  return -1;
}

std::string SkeletonStream::Metadata(std::string_view key) const {
  for (const auto& [k, v] : metadata) {
    if (k == key) return v;
  }
  return {};
}

double SkeletonStream::NominalFps() const {
  const std::string text = Metadata("fps");
  double fps = 0.0;
  if (!text.empty()) {
    std::from_chars(text.data(), text.data() + text.size(), fps);
    if (fps > 0.0) return fps;
  }
  if (times.size() >= 2) {
    std::vector<double> intervals;
    for (size_t i = 1; i < times.size(); ++i) intervals.push_back(times[i] - times[i - 1]);
    std::nth_element(intervals.begin(), intervals.begin() + intervals.size() / 2, intervals.end());
    const double median = intervals[intervals.size() / 2];
    if (median > 0.0) return 1.0 / median;
  }
  return 30.0;
}

void SkeletonStream::AppendFrame(double time_s, const std::vector<Eigen::Vector3d>& frame_positions,
                                 const std::vector<uint8_t>& frame_tracked) {
  times.push_back(time_s);
  positions.insert(positions.end(), frame_positions.begin(), frame_positions.end());
  tracked.insert(tracked.end(), frame_tracked.begin(), frame_tracked.end());
}

}  // namespace vt::motion
