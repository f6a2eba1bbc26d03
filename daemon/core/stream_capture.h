// Collects a body source's frames into a skeleton stream: what `vtherapist record` writes and
// the library entry of a recorded demonstration is made from. Only joint positions are kept,
// never a depth or camera image (the brief's privacy rule).
#pragma once

#include <string>
#include <vector>

#include "base/result.h"
#include "hal/body_frame.h"
#include "motion/motion_file.h"
#include "motion/skeleton_stream.h"

namespace vt::daemon {

class StreamCapture {
 public:
  // Frames come with `joint_names` (the source's), `source` goes into the stream's
  // `# source:` line.
  StreamCapture(std::vector<std::string> joint_names, const std::string& source);

  // Appends `frame` with `t` counted from the first frame's time. A frame not later than the
  // last one (a source's clock going backwards or stalling), or of another size, is dropped
  // and counted; a joint whose position is not finite is kept as untracked.
  void Add(const hal::BodyFrame& frame);

  const motion::SkeletonStream& stream() const { return stream_; }
  int frames() const { return stream_.frame_count(); }
  int dropped() const { return dropped_; }
  // Seconds from the first frame to the last (0 before two frames).
  double duration_s() const;

 private:
  motion::SkeletonStream stream_;
  double first_time_s_ = 0;
  int dropped_ = 0;
};

// A captured stream as a motion, fitted exactly as an imported skeleton-stream CSV is: written to
// a temporary CSV (its name carries `program` and the process id), read back, removed. When the
// CSV cannot be written, the error says why and `*could_not_write` (when given) is set.
Result<motion::MotionFile> FitCapturedStream(const StreamCapture& capture,
                                             const std::string& program,
                                             bool* could_not_write = nullptr);

}  // namespace vt::daemon
