#include "hal/openni_depth_reader.h"

#include <OpenNI.h>

#include <chrono>
#include <filesystem>
#include <mutex>
#include <thread>
#include <vector>

#include "vision/oni_file_check.h"

namespace vt::hal {
namespace {

// OpenNI2 is initialised once per process and never shut down: shutting down while the file or
// dummy driver still runs its thread crashes some builds, and the process ends anyway.
bool InitializeOpenNi(std::string* why) {
  static std::once_flag once;
  static openni::Status status = openni::STATUS_ERROR;
  static std::string error;
  std::call_once(once, [] {
    status = openni::OpenNI::initialize();
    if (status != openni::STATUS_OK) error = openni::OpenNI::getExtendedError();
  });
  if (status != openni::STATUS_OK && why != nullptr)
    *why = "OpenNI2 initialisation failed: " + error;
  return status == openni::STATUS_OK;
}

std::string OpenNiError(const std::string& what) {
  std::string reason = openni::OpenNI::getExtendedError();
  while (!reason.empty() && (reason.back() == '\n' || reason.back() == ' ')) reason.pop_back();
  return reason.empty() ? what : what + ": " + reason;
}

}  // namespace

struct OpenNiDepthReader::Impl {
  openni::Device device;
  openni::VideoStream stream;
  openni::VideoFrameRef frame;
  std::string uri;
  bool recording = false;
  int frames = 0;
  // Live: frames read. Recording: the number of the last frame read (frames are 1..frames).
  int delivered = 0;
  int skipped = 0;
  bool started = false;

  ~Impl() {
    if (started) {
      stream.stop();
      // OpenNI2's dummy and file drivers crash when destroyed right after stop(): let their
      // reader thread notice first.
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    frame.release();
    stream.destroy();
    device.close();
  }
};

OpenNiDepthReader::OpenNiDepthReader(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
OpenNiDepthReader::~OpenNiDepthReader() = default;

Result<std::unique_ptr<OpenNiDepthReader>> OpenNiDepthReader::Open(
    const std::string& uri_or_path, const OpenNiDepthOptions& options) {
  std::string why;
  if (!InitializeOpenNi(&why)) return Error{uri_or_path, 0, why};
  auto impl = std::make_unique<Impl>();
  std::error_code ec;
  impl->recording = !uri_or_path.empty() && std::filesystem::is_regular_file(uri_or_path, ec);
  impl->uri = uri_or_path;
  const std::string name = uri_or_path.empty() ? std::string("first OpenNI2 sensor") : uri_or_path;
  if (impl->recording) {
    // The driver trusts the file's sizes and offsets: a bad recording is refused by our own
    // check before OpenNI2 sees it.
    auto checked = vision::CheckOniFile(uri_or_path);
    if (!checked.ok()) return checked.error();
  } else if (!uri_or_path.empty() && std::filesystem::path(uri_or_path).has_extension() &&
             std::filesystem::path(uri_or_path).extension() == ".oni") {
    return Error{uri_or_path, 0, "recording not found"};
  }
  std::string chosen = uri_or_path;
  if (chosen.empty()) {
    // ANY_DEVICE would also pick a recording this process has open; only a sensor will do.
    std::vector<std::string> sensors;
    ListOpenNiDevices(&sensors);
    if (sensors.empty()) {
      return Error{name, 0,
                   "no OpenNI2 depth sensor found (Debian's OpenNI2 drives PrimeSense "
                   "and Asus Xtion sensors; it has no Microsoft Kinect v1 driver)"};
    }
    chosen = sensors.front();
  }
  if (impl->device.open(chosen.c_str()) != openni::STATUS_OK) {
    return Error{name, 0,
                 OpenNiError(impl->recording ? "OpenNI2 cannot play this recording"
                                             : "no OpenNI2 depth sensor could be opened")};
  }
  if (!impl->device.hasSensor(openni::SENSOR_DEPTH)) {
    return Error{name, 0, "has no depth stream"};
  }
  if (impl->stream.create(impl->device, openni::SENSOR_DEPTH) != openni::STATUS_OK) {
    return Error{name, 0, OpenNiError("cannot create the depth stream")};
  }
  if (impl->recording) {
    openni::PlaybackControl* playback = impl->device.getPlaybackControl();
    if (playback == nullptr) return Error{name, 0, "no playback control"};
    playback->setRepeatEnabled(false);
    playback->setSpeed(-1.0f);  // A frame each time the reader waits for one.
    impl->frames = playback->getNumberOfFrames(impl->stream);
    if (impl->frames <= 0) return Error{name, 0, "recording holds no depth frames"};
  } else {
    const openni::SensorInfo& info = impl->stream.getSensorInfo();
    const auto& modes = info.getSupportedVideoModes();
    bool found = false;
    for (int i = 0; i < modes.getSize(); ++i) {
      const openni::VideoMode& mode = modes[i];
      if (mode.getResolutionX() == options.width && mode.getResolutionY() == options.height &&
          mode.getFps() == options.fps &&
          mode.getPixelFormat() == openni::PIXEL_FORMAT_DEPTH_1_MM) {
        impl->stream.setVideoMode(mode);
        found = true;
        break;
      }
    }
    if (!found) {
      return Error{name, 0,
                   "offers no " + std::to_string(options.width) + "x" +
                       std::to_string(options.height) + " depth mode in mm at " +
                       std::to_string(options.fps) + " fps"};
    }
  }
  const openni::VideoMode mode = impl->stream.getVideoMode();
  if (mode.getPixelFormat() != openni::PIXEL_FORMAT_DEPTH_1_MM) {
    return Error{name, 0, "depth pixel format is not millimetres"};
  }
  if (mode.getResolutionX() <= 0 || mode.getResolutionY() <= 0) {
    return Error{name, 0, "depth stream has no size"};
  }
  if (impl->stream.start() != openni::STATUS_OK) {
    return Error{name, 0, OpenNiError("cannot start the depth stream")};
  }
  impl->started = true;
  return std::unique_ptr<OpenNiDepthReader>(new OpenNiDepthReader(std::move(impl)));
}

DepthReadStatus OpenNiDepthReader::Read(int timeout_ms, vision::DepthImage* image,
                                        std::string* why) {
  if (impl_->recording && impl_->delivered >= impl_->frames) return DepthReadStatus::kEnded;
  openni::VideoStream* streams[] = {&impl_->stream};
  int ready = -1;
  const openni::Status wait = openni::OpenNI::waitForAnyStream(streams, 1, &ready, timeout_ms);
  if (wait == openni::STATUS_TIME_OUT) {
    return DepthReadStatus::kTimeout;
  }
  if (wait != openni::STATUS_OK) {
    if (why != nullptr) *why = OpenNiError("waiting for a depth frame failed");
    return DepthReadStatus::kFailed;
  }
  if (impl_->stream.readFrame(&impl_->frame) != openni::STATUS_OK || !impl_->frame.isValid()) {
    if (why != nullptr) *why = OpenNiError("reading a depth frame failed");
    return DepthReadStatus::kFailed;
  }
  const openni::VideoFrameRef& f = impl_->frame;
  const int w = f.getWidth();
  const int h = f.getHeight();
  const size_t needed = static_cast<size_t>(w) * h * sizeof(uint16_t);
  if (w <= 0 || h <= 0 || f.getData() == nullptr || static_cast<size_t>(f.getDataSize()) < needed ||
      f.getStrideInBytes() < w * static_cast<int>(sizeof(uint16_t))) {
    if (why != nullptr) *why = "depth frame has a wrong size";
    return DepthReadStatus::kFailed;
  }
  image->intrinsics = intrinsics();
  image->intrinsics.width = w;
  image->intrinsics.height = h;
  image->timestamp_us = f.getTimestamp();
  image->depth_mm.resize(static_cast<size_t>(w) * h);
  const auto* bytes = static_cast<const uint8_t*>(f.getData());
  for (int v = 0; v < h; ++v) {
    const auto* row =
        reinterpret_cast<const uint16_t*>(bytes + static_cast<size_t>(v) * f.getStrideInBytes());
    std::copy(row, row + w, image->depth_mm.begin() + static_cast<ptrdiff_t>(v) * w);
  }
  CountDelivered(f.getFrameIndex());
  return DepthReadStatus::kFrame;
}

void OpenNiDepthReader::CountDelivered(int frame_number) {
  if (!impl_->recording) {
    ++impl_->delivered;
    return;
  }
  // A recording's frames carry their number in the file, 1..frames (CheckOniBytes checked
  // them). The file driver can replace a frame not yet read with the next one when the reader
  // falls behind (one frame waits per stream, and every wait pokes the player), so the number,
  // not a count, says how far playback is and how many frames were skipped.
  const int number = frame_number > impl_->delivered && frame_number <= impl_->frames
                         ? frame_number
                         : impl_->delivered + 1;
  impl_->skipped += number - impl_->delivered - 1;
  impl_->delivered = number;
}

int OpenNiDepthReader::skipped_frames() const { return impl_->skipped; }

bool OpenNiDepthReader::is_recording() const { return impl_->recording; }
int OpenNiDepthReader::recording_frames() const { return impl_->frames; }

vision::DepthIntrinsics OpenNiDepthReader::intrinsics() const {
  vision::DepthIntrinsics k;
  const openni::VideoMode mode = impl_->stream.getVideoMode();
  k.width = mode.getResolutionX();
  k.height = mode.getResolutionY();
  k.hfov_rad = impl_->stream.getHorizontalFieldOfView();
  k.vfov_rad = impl_->stream.getVerticalFieldOfView();
  return k;
}

Eigen::Vector3d OpenNiDepthReader::DepthToWorld(int u, int v, uint16_t depth_mm) const {
  float x = 0, y = 0, z = 0;
  openni::CoordinateConverter::convertDepthToWorld(impl_->stream, u, v, depth_mm, &x, &y, &z);
  return Eigen::Vector3d(x, y, z) / 1000.0;
}

std::string OpenNiDepthReader::Describe() const {
  const vision::DepthIntrinsics k = intrinsics();
  const std::string size = std::to_string(k.width) + "x" + std::to_string(k.height);
  if (impl_->recording) {
    return "recording " + impl_->uri + " (" + std::to_string(impl_->frames) + " frames, " + size +
           ")";
  }
  const openni::DeviceInfo& info = impl_->device.getDeviceInfo();
  return std::string("sensor ") + info.getVendor() + " " + info.getName() + " at " + info.getUri() +
         " (" + size + " at " + std::to_string(impl_->stream.getVideoMode().getFps()) + " fps)";
}

bool ListOpenNiDevices(std::vector<std::string>* uris, std::string* why) {
  uris->clear();
  if (!InitializeOpenNi(why)) return false;
  openni::Array<openni::DeviceInfo> devices;
  openni::OpenNI::enumerateDevices(&devices);
  for (int i = 0; i < devices.getSize(); ++i) {
    // Recordings opened in this process are listed as devices too; only sensors count here.
    std::error_code ec;
    if (std::filesystem::exists(devices[i].getUri(), ec)) continue;
    uris->push_back(devices[i].getUri());
  }
  return true;
}

}  // namespace vt::hal
