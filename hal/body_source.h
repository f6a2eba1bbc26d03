// The body-source interface: where the daemon's fixed-rate loop gets "the latest body frame"
// each tick (DESIGN.md, "hal/"). Backends: a depth device with the project's tracker, a replay
// of a recording (hal/replay_body_source.h), a simulated patient; chosen by configuration.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "base/result.h"
#include "hal/body_frame.h"
#include "motion/parameterized_player.h"

namespace vt::motion {
class PreparedExercise;
}

namespace vt::hal {

// What the screen shows as the therapist starts a repetition. The loop's write stage hands it to
// the body source: one that plays a patient watching the screen follows it, a sensor ignores it.
struct RepetitionCue {
  int index = 0;       // 0-based within the exercise
  double start_s = 0;  // on the clock Poll is given
  motion::Prescription parameters;
  // The exercise as played (after the clinician's correction), shared read-only.
  std::shared_ptr<const motion::PreparedExercise> exercise;
};

// What the USB hotplug watch (hal/usb_hotplug.h) saw of a depth sensor.
enum class DeviceEvent { kUnplugged, kPlugged };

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
  // any subset. Fixed, except that an Observe may change them (a simulated patient that starts
  // copying another exercise): a caller that keeps them reads them again after Observe.
  virtual const std::vector<std::string>& joint_names() const = 0;

  // The newest frame at or before `now_s` (seconds, the caller's steady clock) when there is one
  // not delivered before. Non-blocking and never throws; `frame` is caller-owned and is written
  // only for kNewFrame and kNoPerson (resized to joint_names().size() when its size differs).
  virtual SourceStatus Poll(double now_s, BodyFrame* frame) = 0;

  // What the source is, for status screens and logs, e.g. "replay of FILE".
  virtual std::string Describe() const = 0;

  // The loop's write stage: what the therapist started showing. Default: nothing. An error says
  // why the source could not follow it; the loop goes on.
  virtual Status Observe(const RepetitionCue& cue) {
    (void)cue;
    return {};
  }

  // The source's device was unplugged or plugged back (from the hotplug watch). Default: nothing
  // (a source without a device, or one that finds out by itself).
  virtual void OnDeviceEvent(DeviceEvent event) { (void)event; }

 protected:
  BodySource() = default;
};

}  // namespace vt::hal
