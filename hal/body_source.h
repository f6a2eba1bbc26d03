// The body-source interface: where the daemon's fixed-rate loop gets "the latest body frame"
// each tick (DESIGN.md, "hal/"). Backends: a depth device with the project's tracker, a replay
// of a recording (hal/replay_body_source.h), a simulated patient; chosen by configuration.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "hal/body_frame.h"

namespace vt::hal {

// What one Poll found.
enum class SourceStatus {
  kNewFrame,      // `frame` holds a frame not delivered before, with at least one joint tracked.
  kNoNewFrame,    // Nothing since the last Poll; `frame` is untouched.
  kNoPerson,      // The source works but tracks nobody: `frame` holds a new, all-untracked frame.
  kEnded,         // A finite recording is over and every frame was delivered; `frame` untouched.
  kDisconnected,  // The device is gone (unplugged, failed); `frame` untouched. It may come back.
};

// A short lowercase name of `status` for logs and status screens, e.g. "no-person".
constexpr std::string_view SourceStatusName(SourceStatus status) {
  switch (status) {
    case SourceStatus::kNewFrame:
      return "new-frame";
    case SourceStatus::kNoNewFrame:
      return "no-new-frame";
    case SourceStatus::kNoPerson:
      return "no-person";
    case SourceStatus::kEnded:
      return "ended";
    case SourceStatus::kDisconnected:
      return "disconnected";
  }
  return "unknown";
}

// A source of tracked bodies. Owned by the daemon and used from its loop thread only; backends
// own their device handles, so a source is neither copyable nor movable through this interface.
class BodySource {
 public:
  virtual ~BodySource() = default;
  BodySource(const BodySource&) = delete;
  BodySource& operator=(const BodySource&) = delete;

  // The joints every frame carries, in frame order: Kinect v2 names (motion/kinect_joints.h),
  // any subset. Fixed for the source's lifetime.
  virtual const std::vector<std::string>& joint_names() const = 0;

  // The newest frame at or before `now_s` (seconds, the caller's steady clock) when there is one
  // not delivered before. Non-blocking and never throws; `frame` is caller-owned and is written
  // only for kNewFrame and kNoPerson (resized to joint_names().size() when its size differs).
  virtual SourceStatus Poll(double now_s, BodyFrame* frame) = 0;

  // What the source is, for status screens and logs, e.g. "replay of FILE".
  virtual std::string Describe() const = 0;

 protected:
  BodySource() = default;
};

}  // namespace vt::hal
