#include "motion/performance_score.h"

#include <algorithm>
#include <cmath>

#include "motion/exercise_target.h"
#include "motion/forward_kinematics.h"

namespace vt::motion {

namespace {

// The performance's frames as tracked points with their times (seconds from the first frame).
struct TrackedFrames {
  std::vector<BodyPoints> points;
  std::vector<double> times;
};

TrackedFrames FramesOf(const Exercise& performance) {
  TrackedFrames frames;
  if (performance.file.stream) {
    const SkeletonStream& stream = *performance.file.stream;
    const StreamBodyPoints extract(stream.joint_names);
    const size_t joints = static_cast<size_t>(stream.joint_count());
    for (int f = 0; f < stream.frame_count(); ++f) {
      const size_t offset = static_cast<size_t>(f) * joints;
      frames.points.push_back(
          extract.Extract(std::span(stream.positions).subspan(offset, joints),
                          std::span(stream.tracked).subspan(offset, joints)));
      frames.times.push_back(stream.times[f] - stream.times.front());
    }
    return frames;
  }
  const Skeleton& skeleton = performance.skeleton();
  const auto joints = BodyPointJoints(performance.analysis.roles);
  const auto positions = ClipModelPositions(skeleton, performance.clip);
  ModelPose pose;
  pose.Resize(skeleton.joint_count());
  const size_t n = static_cast<size_t>(skeleton.joint_count());
  for (int f = 0; f < performance.clip.frame_count(); ++f) {
    std::copy_n(positions.begin() + static_cast<std::ptrdiff_t>(f * n), n, pose.positions.begin());
    frames.points.push_back(BodyPointsFromModel(joints, pose));
    frames.times.push_back(f / performance.clip.fps());
  }
  return frames;
}

// Piecewise-linear map from the performance's time to the demonstration's through matching
// knots (both increasing, same count, first 0).
double MapTime(double t, const std::vector<double>& from, const std::vector<double>& to) {
  if (t <= from.front()) return to.front();
  for (size_t i = 1; i < from.size(); ++i) {
    if (t <= from[i]) {
      const double span = from[i] - from[i - 1];
      const double u = span > 0 ? (t - from[i - 1]) / span : 1.0;
      return to[i - 1] + u * (to[i] - to[i - 1]);
    }
  }
  return to.back();
}

}  // namespace

Result<PerformanceScore> ScorePerformance(const Exercise& exercise, const Exercise& performance,
                                          const ComplianceSettings& settings) {
  auto target = ExerciseTarget::Build(exercise.skeleton(), exercise.clip, exercise.analysis);
  if (!target) return target.error();
  const TrackedFrames frames = FramesOf(performance);
  if (frames.points.empty()) return Error{"", 0, "the performance has no frames"};

  const double fps = exercise.clip.fps();
  const double e_end = (exercise.clip.frame_count() - 1) / fps;
  const double e1 = exercise.analysis.apex.apex1 / fps;
  const double e2 = exercise.analysis.apex.apex2 / fps;
  const double p_end = frames.times.back();
  PerformanceScore result;
  std::vector<double> from = {0.0, p_end}, to = {0.0, e_end};
  if (performance.analysis.parameterizable) {
    const double pfps = performance.clip.fps();
    const double p1 = std::min(performance.analysis.apex.apex1 / pfps, p_end);
    const double p2 = std::clamp(performance.analysis.apex.apex2 / pfps, p1, p_end);
    from = {0.0, p1, p2, p_end};
    to = {0.0, e1, e2, e_end};
  } else {
    result.alignment = PerformanceAlignment::kUniform;
  }

  ComplianceSettings offline = settings;
  offline.reaction_time_s = 0;
  ComplianceTracker tracker(*target, offline);
  const auto& demo = target->frames();
  tracker.BeginRepetition(0, demo[exercise.analysis.apex.apex1], 1.0, e2 - e1);
  for (size_t k = 0; k < frames.points.size(); ++k) {
    const double t = frames.times[k];
    const double tau = MapTime(t, from, to);
    const int f = std::clamp(static_cast<int>(std::lround(tau * fps)), 0,
                             static_cast<int>(demo.size()) - 1);
    const PlaybackPhase phase = tau < e1   ? PlaybackPhase::kInit
                                : tau < e2 ? PlaybackPhase::kHold
                                           : PlaybackPhase::kReturn;
    tracker.Observe(t, phase, demo[f], tracker.ObservePatient(t, frames.points[k]));
  }
  result.metrics = tracker.FinishRepetition();
  return result;
}

}  // namespace vt::motion
