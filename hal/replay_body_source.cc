#include "hal/replay_body_source.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <utility>

#include "motion/skeleton_stream_csv.h"

namespace vt::hal {
namespace {

// Keeps pass * frame_count + index far below INT64_MAX whatever the clock does.
constexpr double kMaxSequence = 4.0e18;

void CheckConsistent(const motion::SkeletonStream& stream, const ReplayOptions& options) {
  const size_t expected = static_cast<size_t>(stream.frame_count()) * stream.joint_count();
  if (stream.positions.size() != expected || stream.tracked.size() != expected) {
    throw std::invalid_argument("ReplayBodySource: positions/tracked do not hold " +
                                std::to_string(stream.frame_count()) + " frames of " +
                                std::to_string(stream.joint_count()) + " joints");
  }
  for (int i = 0; i < stream.frame_count(); ++i) {
    if (!std::isfinite(stream.times[i]) || (i > 0 && !(stream.times[i] > stream.times[i - 1]))) {
      throw std::invalid_argument("ReplayBodySource: frame " + std::to_string(i) +
                                  " time is not finite and after the previous frame's");
    }
  }
  if (!std::isfinite(options.start_offset_s)) {
    throw std::invalid_argument("ReplayBodySource: start_offset_s is not finite");
  }
}

}  // namespace

ReplayBodySource::ReplayBodySource(motion::SkeletonStream stream, ReplayOptions options,
                                   std::string name)
    : stream_(std::move(stream)), options_(options), name_(std::move(name)) {
  CheckConsistent(stream_, options_);
  double frame_interval_s = 1.0 / stream_.NominalFps();
  // An absurd `fps` metadata value must not make a pass empty or endless.
  if (!std::isfinite(frame_interval_s) || frame_interval_s <= 0.0) frame_interval_s = 1.0 / 30.0;
  const double span_s =
      stream_.frame_count() > 0 ? stream_.times.back() - stream_.times.front() : 0.0;
  pass_duration_s_ = span_s + frame_interval_s;
  max_passes_ = std::floor(kMaxSequence / std::max(stream_.frame_count(), 1));
}

Result<std::unique_ptr<ReplayBodySource>> ReplayBodySource::Open(const std::string& csv_path,
                                                                 ReplayOptions options) {
  auto stream = motion::ReadSkeletonStreamCsvFile(csv_path);
  if (!stream.ok()) return stream.error();
  return std::make_unique<ReplayBodySource>(std::move(stream).value(), options, csv_path);
}

int64_t ReplayBodySource::DueSequence(double recording_time_s) const {
  const double t = recording_time_s + kFrameTimeToleranceS;
  if (!(t >= 0.0)) return -1;  // Also NaN.
  const auto& times = stream_.times;
  // Index of the newest frame stamped at or before `in_pass_s` into a pass.
  auto newest_at = [&times](double in_pass_s) {
    const auto after = std::upper_bound(times.begin(), times.end(), times.front() + in_pass_s);
    return std::max<int64_t>(after - times.begin() - 1, 0);
  };
  if (!options_.loop) return newest_at(t);

  double passes = std::floor(t / pass_duration_s_);
  double in_pass_s = t - passes * pass_duration_s_;
  // Rounding can put `in_pass_s` a hair outside [0, pass); move it to the pass it belongs to.
  if (in_pass_s < 0.0) {
    passes -= 1.0;
    in_pass_s += pass_duration_s_;
  } else if (in_pass_s >= pass_duration_s_) {
    passes += 1.0;
    in_pass_s -= pass_duration_s_;
  }
  // A clock that jumps absurdly far saturates rather than overflowing.
  if (!(passes <= max_passes_)) return static_cast<int64_t>(max_passes_) * stream_.frame_count();
  return static_cast<int64_t>(passes) * stream_.frame_count() + newest_at(in_pass_s);
}

bool ReplayBodySource::CopyFrame(int64_t sequence, BodyFrame* frame) const {
  const int64_t frame_count = stream_.frame_count();
  const int index = static_cast<int>(sequence % frame_count);
  const auto pass = static_cast<double>(sequence / frame_count);
  frame->time_s = stream_.times[index] + pass * pass_duration_s_;

  const auto joint_count = static_cast<size_t>(stream_.joint_count());
  // resize() is a no-op, so no allocation, when the caller reuses the frame.
  frame->positions.resize(joint_count);
  frame->tracked.resize(joint_count);
  const size_t first = static_cast<size_t>(index) * joint_count;
  std::copy_n(stream_.positions.begin() + first, joint_count, frame->positions.begin());
  std::copy_n(stream_.tracked.begin() + first, joint_count, frame->tracked.begin());
  return std::any_of(frame->tracked.begin(), frame->tracked.end(),
                     [](uint8_t tracked) { return tracked != 0; });
}

SourceStatus ReplayBodySource::Poll(double now_s, BodyFrame* frame) {
  if (stream_.frame_count() == 0) return SourceStatus::kEnded;
  if (frame == nullptr || !std::isfinite(now_s)) return SourceStatus::kNoNewFrame;
  if (!started_) {
    started_ = true;
    start_now_s_ = now_s;
    // Frames before the start offset are skipped on purpose, not dropped.
    last_delivered_sequence_ = std::max<int64_t>(DueSequence(options_.start_offset_s), 0) - 1;
  }
  const double recording_time_s = now_s - start_now_s_ + options_.start_offset_s;
  const int64_t due = DueSequence(recording_time_s);
  // A clock that went backwards yields an older frame than the last one: nothing new.
  if (due > last_delivered_sequence_) {
    dropped_frames_ += due - last_delivered_sequence_ - 1;
    last_delivered_sequence_ = due;
    return CopyFrame(due, frame) ? SourceStatus::kNewFrame : SourceStatus::kNoPerson;
  }
  const bool last_frame_delivered = last_delivered_sequence_ == stream_.frame_count() - 1;
  if (!options_.loop && last_frame_delivered &&
      recording_time_s + kFrameTimeToleranceS >= pass_duration_s_) {
    return SourceStatus::kEnded;
  }
  return SourceStatus::kNoNewFrame;
}

std::string ReplayBodySource::Describe() const {
  char duration[32];
  std::snprintf(duration, sizeof duration, "%.2f",
                stream_.frame_count() > 0 ? pass_duration_s_ : 0.0);
  return "replay of " + name_ + " (" + std::to_string(stream_.frame_count()) + " frames, " +
         duration + " s" + (options_.loop ? ", looping" : "") + ")";
}

int ReplayBodySource::dropped_frames() const {
  return static_cast<int>(std::min<int64_t>(dropped_frames_, INT_MAX));
}

}  // namespace vt::hal
