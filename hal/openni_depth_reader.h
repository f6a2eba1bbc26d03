// Depth frames from OpenNI2: a live sensor (by URI, or the first one found) or an .oni recording
// played by OpenNI2's own file driver. No OpenNI2 header leaks out of this backend.
//
// Debian's OpenNI2 ships the PS1080 (PrimeSense, Asus Xtion, Structure Sensor) and PSLink
// drivers and the OniFile player, but no driver for the Microsoft Kinect v1 (that needs
// libfreenect's OpenNI2 driver, not packaged): a Kinect v1 is not found by this backend.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>

#include "base/result.h"
#include "vision/depth_image.h"

namespace vt::hal {

struct OpenNiDepthOptions {
  // Video mode asked of a live sensor: 320x240 or 640x480 at `fps`. Ignored for a recording.
  int width = 320;
  int height = 240;
  int fps = 30;
};

// What one Read found.
enum class DepthReadStatus {
  kFrame,    // `image` holds a new frame.
  kTimeout,  // Nothing arrived within the timeout (a live sensor may still deliver later).
  kEnded,    // A recording is over: its last frame was delivered (see skipped_frames()).
  kFailed,   // The device or file failed (unplugged, corrupt); reopen to go on.
};

// One open depth stream. Move-only through the unique_ptr Open returns; not thread-safe.
class OpenNiDepthReader {
 public:
  // Opens `uri_or_path`: an existing file is played as a recording (no repeat, as fast as it is
  // read); "" opens the first sensor found; anything else is a device URI. The error says what
  // failed and OpenNI2's own reason (a missing, garbage or truncated file, no device, no depth
  // stream, a pixel format other than millimetres).
  static Result<std::unique_ptr<OpenNiDepthReader>> Open(const std::string& uri_or_path,
                                                         const OpenNiDepthOptions& options = {});

  ~OpenNiDepthReader();
  OpenNiDepthReader(const OpenNiDepthReader&) = delete;
  OpenNiDepthReader& operator=(const OpenNiDepthReader&) = delete;

  // Waits up to `timeout_ms` (>= 0) for the next frame and copies it into `image` (size,
  // field of view from the stream, timestamp in microseconds). On kFailed, `why` (if not null)
  // says why.
  DepthReadStatus Read(int timeout_ms, vision::DepthImage* image, std::string* why = nullptr);

  // Whether this plays a recording, and its frame count (0 for a live sensor).
  bool is_recording() const;
  int recording_frames() const;
  // A recording's frames the file driver dropped before they were read (it keeps one frame
  // waiting per stream; a reader that falls behind, on a loaded machine, loses the older one).
  int skipped_frames() const;
  // The stream's field of view and size, as depth-to-world uses them.
  vision::DepthIntrinsics intrinsics() const;
  // The sensor-frame point (metres) at pixel (u, v) and depth `depth_mm`, computed by OpenNI2's
  // own CoordinateConverter from the device's field of view.
  Eigen::Vector3d DepthToWorld(int u, int v, uint16_t depth_mm) const;
  // "recording FILE (N frames, WxH)" or "sensor NAME at URI (WxH at F fps)".
  std::string Describe() const;

 private:
  struct Impl;
  explicit OpenNiDepthReader(std::unique_ptr<Impl> impl);
  // Advances the count of frames read by the one numbered `frame_number` (OpenNI2's index).
  void CountDelivered(int frame_number);
  std::unique_ptr<Impl> impl_;
};

// Whether OpenNI2 initialises here, and the URIs of the sensors it finds now (empty on a
// machine with none). `why` gets OpenNI2's error when it does not initialise.
bool ListOpenNiDevices(std::vector<std::string>* uris, std::string* why = nullptr);

}  // namespace vt::hal
