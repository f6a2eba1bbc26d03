// A body source that replays a recorded skeleton stream against the caller's clock: the
// development backend that lets the whole appliance run without a sensor (DESIGN.md, "hal/").
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "base/result.h"
#include "hal/body_source.h"
#include "motion/skeleton_stream.h"

namespace vt::hal {

struct ReplayOptions {
  // Start again from the first frame after the last one, the clock (and BodyFrame::time_s)
  // continuing; one pass lasts the recording's span plus one frame interval.
  bool loop = false;
  // Seconds into the recording that the first Poll corresponds to; frames before it are skipped
  // (not counted as dropped). Negative delays the first frame by that much.
  double start_offset_s = 0.0;
};

// Replays a motion::SkeletonStream in real time. The first Poll fixes the start: the recording's
// first frame maps to that `now_s` (minus start_offset_s); each later Poll delivers the newest
// frame due by then. Recording time is measured from the first frame's `t`. Not thread-safe.
class ReplayBodySource : public BodySource {
 public:
  // A frame is due this much before its stamped time: the CSV stores `t` to the millisecond, so
  // a frame may be stamped up to 0.5 ms late, and ticks at the recording's own rate would
  // otherwise land just before their frame and drop it.
  static constexpr double kFrameTimeToleranceS = 1e-3;

  // Replays `stream`; `name` says where it came from, for Describe(). Throws
  // std::invalid_argument (at start-up, never from Poll) when the stream is inconsistent:
  // positions/tracked not frame_count() * joint_count() long, or times not finite and strictly
  // increasing; or when options.start_offset_s is not finite.
  explicit ReplayBodySource(motion::SkeletonStream stream, ReplayOptions options = {},
                            std::string name = "an in-memory recording");

  // Reads the skeleton-stream CSV at `csv_path` and replays it; a read or parse error is
  // returned unchanged (file, line, reason).
  static Result<std::unique_ptr<ReplayBodySource>> Open(const std::string& csv_path,
                                                        ReplayOptions options = {});

  // The stream's joint names, in its column order.
  const std::vector<std::string>& joint_names() const override { return stream_.joint_names; }

  // kNewFrame / kNoPerson with the newest due frame when it was not delivered before;
  // kNoNewFrame when it was, when `now_s` went backwards or is not finite, or when `frame` is
  // null; kEnded once the last frame was delivered and the recording's span plus one frame
  // interval has passed (never when looping, always for a stream with no frames). Frames
  // passed over by a jump of the clock are dropped and counted. Allocates only when `frame`
  // has the wrong size.
  SourceStatus Poll(double now_s, BodyFrame* frame) override;

  // "replay of NAME (F frames, D s[, looping])".
  std::string Describe() const override;

  // Frames never delivered because the clock jumped past them (0 when every Poll comes at least
  // once per frame interval); saturates at INT_MAX.
  int dropped_frames() const;

  // The recording being replayed.
  const motion::SkeletonStream& stream() const { return stream_; }

 private:
  // The absolute number (pass * frame_count() + frame index) of the newest frame due at
  // `recording_time_s` seconds after the first frame, or -1 when none is due yet.
  int64_t DueSequence(double recording_time_s) const;
  // Copies frame `sequence` into `frame`; returns whether any joint is tracked in it.
  bool CopyFrame(int64_t sequence, BodyFrame* frame) const;

  motion::SkeletonStream stream_;
  ReplayOptions options_;
  std::string name_;
  // One pass of the recording: its span plus one frame interval, seconds, > 0.
  double pass_duration_s_ = 0.0;
  // The most passes DueSequence counts before saturating, so sequences fit in int64_t.
  double max_passes_ = 0.0;

  bool started_ = false;
  double start_now_s_ = 0.0;
  int64_t last_delivered_sequence_ = -1;
  int64_t dropped_frames_ = 0;
};

}  // namespace vt::hal
