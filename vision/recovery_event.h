// The events the tracker must come back from (issue #19, "Recovery"): the patient leaving the
// view and coming back, and one arm hidden for a while behind something held in front of it.
// They are drawn into a depth world's frames, so `eval-tracker --event` and the tests measure how
// many frames the tracker needs after the event ends (vision/tracker_recovery.h).
#pragma once

#include <optional>
#include <string_view>

#include "vision/depth_image.h"
#include "vision/ideal_depth.h"
#include "vision/kinect_frame.h"

namespace vt::vision {

enum class RecoveryEvent {
  kLeave,        // nobody in view: the patient's pixels read nothing
  kArmOccluded,  // a board between the sensor and the patient's right arm
};

// "leave" or "occlude".
std::string_view RecoveryEventName(RecoveryEvent event);
std::optional<RecoveryEvent> RecoveryEventFromName(std::string_view name);

// How long an event lasts, 1 s as the issue asks, and the least time before it (for the tracker to
// settle) and after it (to come back in). The event starts a third of the way into the rest of
// the recording, so a one-repetition recording (2 s) holds it.
inline constexpr double kRecoveryEventSeconds = 1.0;
inline constexpr double kRecoverySettleSeconds = 0.5;
struct RecoveryWindow {
  int first = 0;  // first frame of the event
  int end = 0;    // first frame after it
  bool Contains(int frame) const { return frame >= first && frame < end; }
};
// The window for a recording of `frame_count` frames at `fps`; empty (first == end) when the
// recording is too short to hold the event with kRecoverySettleSeconds before and after it.
RecoveryWindow RecoveryWindowFor(int frame_count, double fps);

// Removes the patient from `image`, the frame `ideal` describes: their pixels, and any within
// two pixels of them (the sensor model's edges), read nothing. The room behind is not known, so
// the person leaves a hole, which a tracker must treat as nobody there.
void RemovePerson(const IdealDepth& ideal, DepthImage* image);

// The gap between the board and the nearest joint of the arm it hides, and how far the board
// reaches beyond the arm's joints, metres.
inline constexpr double kOccluderGapM = 0.35;
inline constexpr double kOccluderMarginM = 0.10;
// Holds a flat board, facing the sensor, in front of the patient's right arm (Kinect side 1 of
// `truth`, the frame's true joints in the sensor frame): every pixel within kOccluderMarginM of
// the projected shoulder-elbow-wrist-hand box reads the board. No-op when the truth lacks the arm.
void OccludeRightArm(const KinectFrame& truth, DepthImage* image);

}  // namespace vt::vision
