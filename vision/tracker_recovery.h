// How soon the tracker comes back after a recovery event (vision/recovery_event.h; issue #19:
// "after the person leaves and comes back, or after a 1 s occlusion of an arm, the joints are
// within 5 cm within 3 frames").
//
// Counted twice: against the truth, and against the same tracker's output on the same frames
// without the event. The first is the goal; the second separates coming back from being
// accurate, since a tracker that is 8 cm off on a body can never come back within 5 cm of it.
#pragma once

#include <optional>

#include "base/result.h"
#include "motion/skeleton_stream.h"
#include "vision/recovery_event.h"

namespace vt::vision {

inline constexpr double kRecoveredDistanceM = 0.05;
inline constexpr int kRecoveryFrameGoal = 3;

struct RecoveryResult {
  // Whether every arm joint was within kRecoveredDistanceM of the truth on the frame before the
  // event: only then can coming back within it be asked for.
  bool settled_before = false;
  // The frames after the event until every arm joint (tracker_evaluation.h's six) the reference
  // reports is reported within kRecoveredDistanceM of it: 1 when the event's first frame after
  // is already within; nullopt when no frame up to the recording's end is.
  std::optional<int> frames_to_truth;
  std::optional<int> frames_to_undisturbed;

  bool RecoveredFromTruth() const {
    return frames_to_truth && *frames_to_truth <= kRecoveryFrameGoal;
  }
  bool RecoveredToUndisturbed() const {
    return frames_to_undisturbed && *frames_to_undisturbed <= kRecoveryFrameGoal;
  }
};

// `truth`, `tracked` (with the event in `window`) and `undisturbed` (the same tracker without
// it) frame by frame, each with the six arm joints' columns. Errors name the missing column or
// a frame count that differs.
Result<RecoveryResult> MeasureRecovery(const motion::SkeletonStream& truth,
                                       const motion::SkeletonStream& tracked,
                                       const motion::SkeletonStream& undisturbed,
                                       RecoveryWindow window);

}  // namespace vt::vision
