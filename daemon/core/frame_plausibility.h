// Which body frames the loop trusts (issue #9). A frame from the body source is discarded before
// compliance, the recorder or the screen see it when its time does not move on (the same frame
// again, or one out of order), when a tracked joint is not a finite number, or when a tracked
// joint moved faster than a person's joint can; the loop then carries on as if no frame had come
// that tick, so a long run of bad frames reads as "nobody in view" and pauses the session. The
// discarded frames are counted by reason for the status line. Allocation-free once sized.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "hal/body_frame.h"

namespace vt::daemon {

// Why a frame was discarded.
enum class FrameFault {
  kNone,           // plausible: the loop uses it
  kWrongSize,      // positions and tracked of different sizes
  kNonFinite,      // the frame's time, or a tracked joint's position, is NaN or infinite
  kTimeBackwards,  // its time is before the last accepted frame's (by less than kClockResetS)
  kTimeStalled,    // its time equals the last accepted frame's: the same frame delivered again
  kJump,           // a tracked joint moved faster than kMaxJointSpeedMps since it was last seen
};
inline constexpr int kFrameFaultCount = 6;

// "none", "wrong-size", "non-finite", "time-backwards", "time-stalled", "jump".
std::string_view FrameFaultName(FrameFault fault);

class FramePlausibility {
 public:
  // The fastest a tracked joint may move between two frames, metres per second. The wrist, the
  // fastest joint in a shoulder exercise, peaks under 2 m/s in rehabilitation movements and near
  // 3 m/s in brisk everyday reaching; sensor noise adds a few centimetres per frame (under 1.5 m/s
  // at 30 Hz). A tracker losing a joint (snapping to the background or to the other arm) moves it
  // 0.5-3 m within one frame interval, 15-90 m/s. 10 m/s sits between the two with a margin of
  // three on the side of the person, so real motion is never discarded.
  static constexpr double kMaxJointSpeedMps = 10.0;
  // Time steps shorter than one Kinect frame interval (1/30 s) count as one: position noise over
  // a tiny step would read as an enormous speed.
  static constexpr double kMinStepS = 1.0 / 30;
  // A frame this much or more before the last accepted one, seconds, means the source's clock
  // started over (a device reopened by its driver): the frame is accepted and the references
  // start afresh. A smaller step back is a late frame and is discarded.
  static constexpr double kClockResetS = 1.0;
  // This many frames in a row that agree with one another (no joint faster than
  // kMaxJointSpeedMps from one to the next) but not with the reference replace it, the last of
  // them accepted: the reference itself was the bad frame (a spike in the first frame after a
  // reset), or the tracker relocked on the person elsewhere. The first of them are discarded.
  static constexpr int kRelockFrames = 3;

  // Checks `frame` against the frames accepted before; when plausible (kNone) it becomes the
  // reference for the next. Counts what it discards. Never throws; allocates only when the
  // number of joints changes (and for the first jump).
  FrameFault Check(const hal::BodyFrame& frame);

  // Forgets the references (the source was replaced, or came back after a disconnection); the
  // counts stay.
  void Reset();

  // Frames discarded for `fault` since construction (0 for kNone).
  int64_t discarded(FrameFault fault) const { return discarded_[static_cast<int>(fault)]; }
  // Frames discarded in all, and accepted.
  int64_t discarded_total() const;
  int64_t accepted() const { return accepted_; }
  // What STATUS= says of the discards: "body frames discarded 12 (non-finite 8, jump 4)", or ""
  // when none were.
  std::string DescribeDiscards() const;

 private:
  void Accept(const hal::BodyFrame& frame);
  // Whether no joint tracked in both moved faster than kMaxJointSpeedMps from `from` to `to`.
  static bool Agree(const hal::BodyFrame& from, const hal::BodyFrame& to);

  bool have_time_ = false;
  double last_time_s_ = 0;
  // Per joint: where it was last seen tracked in an accepted frame, and when (seen_ 0: never).
  std::vector<Eigen::Vector3d> last_position_;
  std::vector<double> last_seen_s_;
  std::vector<uint8_t> seen_;
  // The last frame discarded as a jump, and how many agreeing frames in a row ended with it.
  hal::BodyFrame candidate_;
  int candidate_run_ = 0;
  std::array<int64_t, kFrameFaultCount> discarded_{};
  int64_t accepted_ = 0;
};

}  // namespace vt::daemon
