#include "vision/tracker_recovery.h"

#include <array>
#include <string>

#include "vision/tracker_evaluation.h"

namespace vt::vision {
namespace {

using ArmColumns = std::array<int, kArmJointCount>;

Result<ArmColumns> ArmColumnsOf(const motion::SkeletonStream& stream, const char* which) {
  ArmColumns columns{};
  for (size_t j = 0; j < kArmJointCount; ++j) {
    columns[j] = stream.JointIndex(kEvaluatedJoints[j]);
    if (columns[j] < 0) {
      return Error{"", 0, std::string(which) + " has no " + kEvaluatedJoints[j] + " column"};
    }
  }
  return columns;
}

// Whether every arm joint `reference` reports in `frame` is reported by `tracked` within
// kRecoveredDistanceM (a frame where the reference reports none is not "within").
bool Within(const motion::SkeletonStream& reference, const ArmColumns& reference_columns,
            const motion::SkeletonStream& tracked, const ArmColumns& tracked_columns, int frame) {
  int compared = 0;
  for (size_t j = 0; j < kArmJointCount; ++j) {
    if (!reference.is_tracked(frame, reference_columns[j])) continue;
    if (!tracked.is_tracked(frame, tracked_columns[j])) return false;
    const double distance = (reference.position(frame, reference_columns[j]) -
                             tracked.position(frame, tracked_columns[j]))
                                .norm();
    if (!(distance <= kRecoveredDistanceM)) return false;
    ++compared;
  }
  return compared > 0;
}

std::optional<int> FramesUntilWithin(const motion::SkeletonStream& reference,
                                     const ArmColumns& reference_columns,
                                     const motion::SkeletonStream& tracked,
                                     const ArmColumns& tracked_columns, RecoveryWindow window) {
  for (int f = window.end; f < tracked.frame_count(); ++f) {
    if (Within(reference, reference_columns, tracked, tracked_columns, f)) {
      return f - window.end + 1;
    }
  }
  return std::nullopt;
}

}  // namespace

Result<RecoveryResult> MeasureRecovery(const motion::SkeletonStream& truth,
                                       const motion::SkeletonStream& tracked,
                                       const motion::SkeletonStream& undisturbed,
                                       RecoveryWindow window) {
  if (tracked.frame_count() != truth.frame_count() ||
      undisturbed.frame_count() != truth.frame_count()) {
    return Error{"", 0,
                 "the streams differ in length (truth " + std::to_string(truth.frame_count()) +
                     ", tracked " + std::to_string(tracked.frame_count()) + ", undisturbed " +
                     std::to_string(undisturbed.frame_count()) + " frames)"};
  }
  if (!(window.first >= 1 && window.first < window.end && window.end <= truth.frame_count())) {
    return Error{"", 0, "the event's frames are not inside the recording"};
  }
  auto truth_columns = ArmColumnsOf(truth, "the truth");
  if (!truth_columns) return truth_columns.error();
  auto tracked_columns = ArmColumnsOf(tracked, "the tracked stream");
  if (!tracked_columns) return tracked_columns.error();
  auto undisturbed_columns = ArmColumnsOf(undisturbed, "the undisturbed stream");
  if (!undisturbed_columns) return undisturbed_columns.error();

  RecoveryResult result;
  result.settled_before =
      Within(truth, *truth_columns, tracked, *tracked_columns, window.first - 1);
  result.frames_to_truth =
      FramesUntilWithin(truth, *truth_columns, tracked, *tracked_columns, window);
  result.frames_to_undisturbed =
      FramesUntilWithin(undisturbed, *undisturbed_columns, tracked, *tracked_columns, window);
  return result;
}

}  // namespace vt::vision
