// The depth-sensor body source: OpenNI2 depth frames (hal/openni_depth_reader.h) through the
// project's own tracker (vision/depth_tracker.h), for the daemon's loop. Survives the sensor
// being unplugged: Poll says kDisconnected and the source reopens it by itself.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "hal/body_source.h"
#include "hal/openni_depth_reader.h"
#include "vision/depth_tracker.h"

namespace vt::hal {

struct OpenNiBodySourceOptions {
  OpenNiDepthOptions depth;
  vision::DepthTrackerOptions tracker;
  // Seconds between attempts to reopen a missing or failed sensor (> 0).
  double reopen_interval_s = 1.0;
};

// Tracks the person in front of an OpenNI2 sensor (or in an .oni recording). Never throws from
// Poll; not thread-safe. Only joint positions leave it: depth images are never stored.
class OpenNiBodySource : public BodySource {
 public:
  // `uri_or_path`: "" for the first sensor found, a device URI, or an .oni file. Nothing is
  // opened until the first Poll.
  explicit OpenNiBodySource(std::string uri_or_path, OpenNiBodySourceOptions options = {});
  ~OpenNiBodySource() override;

  // vision::DepthTracker::JointNames().
  const std::vector<std::string>& joint_names() const override { return joint_names_; }

  // kNewFrame / kNoPerson for a newly tracked depth frame; kNoNewFrame when none is waiting;
  // kEnded after a recording's last frame; kDisconnected while the sensor is missing or failed
  // (a reopen is tried every reopen_interval_s). BodyFrame::time_s is the frame's timestamp.
  SourceStatus Poll(double now_s, BodyFrame* frame) override;

  // Tells the source its sensor was unplugged (from a UsbHotplugWatch): it closes the device
  // and reports kDisconnected until a reopen succeeds.
  void OnUnplugged();
  // Tells the source a sensor was plugged in: the next Poll tries to reopen at once.
  void OnPlugged();
  // The hotplug watch's news, as OnUnplugged and OnPlugged.
  void OnDeviceEvent(DeviceEvent event) override {
    if (event == DeviceEvent::kPlugged) {
      OnPlugged();
    } else {
      OnUnplugged();
    }
  }

  // "OpenNI2 SENSOR-OR-FILE: <state or last error>".
  std::string Describe() const override;
  // Why the last open or read failed, or "".
  const std::string& last_error() const { return last_error_; }
  // A recording's frames the file driver dropped before they were read (OpenNiDepthReader).
  int skipped_frames() const { return reader_ ? reader_->skipped_frames() : 0; }

 private:
  std::string uri_;
  OpenNiBodySourceOptions options_;
  std::vector<std::string> joint_names_;
  std::unique_ptr<OpenNiDepthReader> reader_;
  vision::DepthTracker tracker_;
  vision::DepthImage image_;
  bool ended_ = false;
  bool attempted_ = false;
  double last_attempt_s_ = 0.0;
  std::string last_error_;
};

}  // namespace vt::hal
