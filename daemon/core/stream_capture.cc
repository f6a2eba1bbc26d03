#include "daemon/core/stream_capture.h"

#include <unistd.h>

#include <Eigen/Core>
#include <filesystem>
#include <system_error>
#include <utility>

#include "motion/skeleton_stream_csv.h"

namespace vt::daemon {

StreamCapture::StreamCapture(std::vector<std::string> joint_names, const std::string& source) {
  stream_.joint_names = std::move(joint_names);
  stream_.metadata = {
      {"source", source},
      {"units", "m"},
      {"frame", "camera (x: sensor's left, y: up, z: from sensor toward the person)"}};
}

void StreamCapture::Add(const hal::BodyFrame& frame) {
  const size_t joints = stream_.joint_names.size();
  if (frame.positions.size() != joints || frame.tracked.size() != joints) {
    ++dropped_;
    return;
  }
  if (stream_.times.empty()) first_time_s_ = frame.time_s;
  const double t = frame.time_s - first_time_s_;
  if (!stream_.times.empty() && !(t > stream_.times.back())) {
    ++dropped_;
    return;
  }
  stream_.times.push_back(t);
  stream_.positions.insert(stream_.positions.end(), frame.positions.begin(), frame.positions.end());
  // A position that is not a number is not a tracked joint (the file could not hold it).
  for (size_t j = 0; j < joints; ++j) {
    stream_.tracked.push_back(frame.tracked[j] != 0 && frame.positions[j].allFinite() ? 1 : 0);
  }
}

double StreamCapture::duration_s() const {
  return stream_.times.size() < 2 ? 0.0 : stream_.times.back() - stream_.times.front();
}

Result<motion::MotionFile> FitCapturedStream(const StreamCapture& capture,
                                             const std::string& program, bool* could_not_write) {
  if (could_not_write != nullptr) *could_not_write = false;
  const std::filesystem::path csv = std::filesystem::temp_directory_path() /
                                    (program + "-record-" + std::to_string(getpid()) + ".csv");
  if (auto written = motion::WriteSkeletonStreamCsvFile(csv.string(), capture.stream()); !written) {
    if (could_not_write != nullptr) *could_not_write = true;
    return written.error();
  }
  auto motion = motion::ReadMotionFile(csv.string());
  std::error_code ec;
  std::filesystem::remove(csv, ec);
  return motion;
}

}  // namespace vt::daemon
