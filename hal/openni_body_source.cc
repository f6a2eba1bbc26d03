#include "hal/openni_body_source.h"

#include <cmath>
#include <utility>

namespace vt::hal {

OpenNiBodySource::OpenNiBodySource(std::string uri_or_path, OpenNiBodySourceOptions options)
    : uri_(std::move(uri_or_path)),
      options_(options),
      joint_names_(vision::DepthTracker::JointNames()),
      tracker_(options.tracker) {}

OpenNiBodySource::~OpenNiBodySource() = default;

void OpenNiBodySource::OnUnplugged() {
  reader_.reset();
  tracker_.Reset();
  last_error_ = "sensor unplugged";
}

void OpenNiBodySource::OnPlugged() { attempted_ = false; }

SourceStatus OpenNiBodySource::Poll(double now_s, BodyFrame* frame) {
  if (ended_) return SourceStatus::kEnded;
  if (frame == nullptr || !std::isfinite(now_s)) return SourceStatus::kNoNewFrame;
  if (reader_ == nullptr) {
    if (attempted_ && now_s - last_attempt_s_ < options_.reopen_interval_s) {
      return SourceStatus::kDisconnected;
    }
    attempted_ = true;
    last_attempt_s_ = now_s;
    auto opened = OpenNiDepthReader::Open(uri_, options_.depth);
    if (!opened.ok()) {
      last_error_ = opened.error().Message();
      return SourceStatus::kDisconnected;
    }
    reader_ = std::move(opened).value();
    tracker_.Reset();
    last_error_.clear();
  }
  std::string why;
  switch (reader_->Read(0, &image_, &why)) {
    case DepthReadStatus::kTimeout:
      return SourceStatus::kNoNewFrame;
    case DepthReadStatus::kEnded:
      ended_ = true;
      return SourceStatus::kEnded;
    case DepthReadStatus::kFailed:
      last_error_ = why;
      reader_.reset();
      tracker_.Reset();
      return SourceStatus::kDisconnected;
    case DepthReadStatus::kFrame:
      break;
  }
  const vision::DepthTrackedBody body = tracker_.Track(image_);
  frame->time_s = static_cast<double>(image_.timestamp_us) / 1e6;
  frame->positions.resize(joint_names_.size());
  frame->tracked.resize(joint_names_.size());
  for (size_t j = 0; j < joint_names_.size(); ++j) {
    frame->positions[j] = body.positions[j];
    frame->tracked[j] = vision::JointReported(body, j) ? 1 : 0;
  }
  return body.tracked ? SourceStatus::kNewFrame : SourceStatus::kNoPerson;
}

std::string OpenNiBodySource::Describe() const {
  const std::string what = uri_.empty() ? std::string("first sensor") : uri_;
  if (reader_ != nullptr) return "OpenNI2 " + reader_->Describe();
  if (ended_) return "OpenNI2 " + what + ": recording ended";
  return "OpenNI2 " + what + ": " + (last_error_.empty() ? "not opened yet" : last_error_);
}

}  // namespace vt::hal
