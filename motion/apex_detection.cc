#include "motion/apex_detection.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "motion/smoothing.h"

namespace vt::motion {
namespace {

using Eigen::Vector3d;

// The nearest frame from `i` in direction `step` that lies at least `span` away from t[i], or
// -1 when there is none.
int FrameAtDistance(const std::vector<Vector3d>& t, int i, int step, double span) {
  const int n = static_cast<int>(t.size());
  for (int f = i + step; f >= 0 && f < n; f += step) {
    if ((t[f] - t[i]).norm() >= span) return f;
  }
  return -1;
}

// Searches frames from `begin` toward `end` (exclusive; step +1 or -1) for an apex: a sharp
// turn between the direction into frame i and the direction out of it (in search order),
// confirmed by the next k frames (in search order) staying within d_t of frame i.
std::optional<int> Search(const std::vector<Vector3d>& t, std::span<const Vector3d> raw, int begin,
                          int end, int step, int k, const ApexDetectionOptions& options) {
  const double cos_threshold = std::cos(options.apex_angle_deg * std::numbers::pi / 180.0);
  const int n = static_cast<int>(t.size());
  // Amplitude is measured from where the search starts (the first or the last frame).
  const Vector3d origin = step > 0 ? t.front() : t.back();
  double farthest = 0;
  for (const Vector3d& p : t) farthest = std::max(farthest, (p - origin).norm());
  for (int i = begin; i != end; i += step) {
    if ((t[i] - origin).norm() < options.min_apex_fraction * farthest) continue;
    const int before = FrameAtDistance(t, i, -step, options.direction_span_m);
    const int after = FrameAtDistance(t, i, step, options.direction_span_m);
    if (before < 0 || after < 0) continue;  // a null vector: stationary
    const Vector3d a = t[i] - t[before];
    const Vector3d b = t[after] - t[i];
    if (a.dot(b) / (a.norm() * b.norm()) >= cos_threshold) continue;  // angle <= threshold
    bool confirmed = true;
    for (int j = 1; j <= k && confirmed; ++j) {
      const int f = i + j * step;
      if (f < 0 || f >= n) break;  // the recording ends: nothing contradicts the apex
      confirmed = (t[f] - t[i]).norm() < options.stationary_distance_m;
    }
    if (!confirmed) continue;
    // The apex is the point of maximum amplitude (§3.3): the turn is seen up to a span before
    // it, so settle on the frame farthest from the origin within the confirmation window, on
    // the unsmoothed trajectory (smoothing carries the motion a few frames into a hold).
    const Vector3d raw_origin = step > 0 ? raw.front() : raw.back();
    int apex = i;
    for (int j = 1; j <= k; ++j) {
      const int f = i + j * step;
      if (f < 0 || f >= n || f == end) break;
      if ((raw[f] - raw_origin).norm() > (raw[apex] - raw_origin).norm()) apex = f;
    }
    return apex;
  }
  return std::nullopt;
}

}  // namespace

ApexDetection DetectApices(std::span<const Vector3d> wrist, double fps,
                           const ApexDetectionOptions& options) {
  ApexDetection out;
  const int n = static_cast<int>(wrist.size());
  if (n < 3) {
    out.reason = "the motion has fewer than 3 frames";
    return out;
  }
  const std::vector<Vector3d> t = MovingMean(wrist, options.smoothing_window);
  const int k = std::max(1, static_cast<int>(std::lround(options.confirm_s * fps)));

  // Skip the initial stationary part: the first frame farther than d_t from the start.
  int start = 0;
  while (start < n && (t[start] - t[0]).norm() <= options.stationary_distance_m) ++start;
  if (start >= n) {
    out.reason = "the wrist never moves more than " +
                 std::to_string(options.stationary_distance_m) + " m from where it starts";
    return out;
  }
  const auto apex1 = Search(t, wrist, start, n - 1, +1, k, options);
  if (!apex1) {
    out.reason = "no apex: the wrist never turns sharply (the motion may end before it returns)";
    return out;
  }
  // The final stationary part, from the end: the last frame farther than d_t from the end.
  int finish = n - 1;
  while (finish > *apex1 && (t[finish] - t[n - 1]).norm() <= options.stationary_distance_m) {
    --finish;
  }
  const auto apex2 = Search(t, wrist, finish, *apex1, -1, k, options);
  out.found = true;
  out.apex1 = *apex1;
  out.apex2 = apex2.value_or(*apex1);
  return out;
}

}  // namespace vt::motion
