// A body source that breaks another one on a schedule, for fault injection against the real
// service (issue #9): it goes between the loop and the source (Service::TakeBodySource /
// ReplaceBodySource) and corrupts the frames that pass through, or withholds them.
//
// The wrapped source is the replay of a real recording in the service tests: the service feeds
// the simulated patient the therapist's repetitions only when the simulated source is the
// service's own body source (not behind a wrapper), so a wrapped simulated patient would stand
// still; a replayed person moves whatever the wrapper does.
#pragma once

#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "hal/body_source.h"

namespace vt::daemon::test_fixture {

// What a FaultWindow does to the frames of its stretch.
enum class BodyFault {
  kNaN,            // the joint's position becomes NaN (still marked tracked)
  kInfinity,       // the joint's x becomes +infinity
  kJump,           // the joint moves `magnitude` metres along x
  kTimeBackwards,  // the frame's time goes back by `magnitude` seconds
  kTimeStalled,    // the frame's time stays at the first corrupted frame's
  kBurst,          // frames come `burst` at once: the loop sees only the newest of each burst
  kVanish,         // the device is gone: kDisconnected (the recording goes on meanwhile)
  kSilent,         // the source says nothing (kNoNewFrame) though it still "works"
};
inline constexpr int kBodyFaultCount = 8;

inline std::string_view BodyFaultName(BodyFault fault) {
  constexpr std::array<std::string_view, kBodyFaultCount> names = {
      "nan", "infinity", "jump", "time-backwards", "time-stalled", "burst", "vanish", "silent"};
  return names[static_cast<int>(fault)];
}

// One stretch of the schedule: `fault` on the frames the inner source delivers from `from_s` to
// before `to_s` of the loop's clock, one in `every` (1: all); kBurst, kVanish and kSilent act on
// the whole stretch.
struct FaultWindow {
  BodyFault fault = BodyFault::kNaN;
  double from_s = 0;
  double to_s = 0;
  int every = 1;           // >= 1
  std::string joint;       // the joint corrupted by kNaN, kInfinity, kJump (a Kinect v2 name)
  double magnitude = 3.0;  // metres for kJump, seconds for kTimeBackwards
  int burst = 4;           // frames per burst for kBurst, >= 2
};

class FaultyBodySource : public hal::BodySource {
 public:
  FaultyBodySource(std::unique_ptr<hal::BodySource> inner, std::vector<FaultWindow> schedule)
      : inner_(std::move(inner)), schedule_(std::move(schedule)), seen_(schedule_.size(), 0) {}

  const std::vector<std::string>& joint_names() const override { return inner_->joint_names(); }

  hal::SourceStatus Poll(double now_s, hal::BodyFrame* frame) override {
    const int w = WindowAt(now_s);
    if (w >= 0 && (schedule_[w].fault == BodyFault::kVanish ||
                   schedule_[w].fault == BodyFault::kSilent)) {
      // The person goes on moving: the inner source is polled and its frame thrown away.
      const hal::SourceStatus inner = inner_->Poll(now_s, &scratch_);
      if (inner == hal::SourceStatus::kNewFrame) ++withheld_;
      return schedule_[w].fault == BodyFault::kVanish ? hal::SourceStatus::kDisconnected
                                                      : hal::SourceStatus::kNoNewFrame;
    }
    const hal::SourceStatus status = inner_->Poll(now_s, frame);
    if (status != hal::SourceStatus::kNewFrame || w < 0) return status;
    const FaultWindow& window = schedule_[w];
    const int64_t n = seen_[w]++;
    if (window.fault == BodyFault::kBurst) {
      // The first burst - 1 frames of each burst are overtaken by the last before the loop
      // polls: they never reach it.
      if ((n + 1) % window.burst != 0) {
        ++withheld_;
        return hal::SourceStatus::kNoNewFrame;
      }
      return status;
    }
    if (n % window.every != 0) return status;
    ++corrupted_[static_cast<int>(window.fault)];
    const int j = JointIndex(window.joint);
    switch (window.fault) {
      case BodyFault::kNaN:
        frame->positions[j].setConstant(std::numeric_limits<double>::quiet_NaN());
        frame->tracked[j] = 1;
        break;
      case BodyFault::kInfinity:
        frame->positions[j].x() = std::numeric_limits<double>::infinity();
        frame->tracked[j] = 1;
        break;
      case BodyFault::kJump:
        frame->positions[j].x() += window.magnitude;
        frame->tracked[j] = 1;
        break;
      case BodyFault::kTimeBackwards:
        frame->time_s -= window.magnitude;
        break;
      case BodyFault::kTimeStalled:
        if (!std::isfinite(stalled_at_[w])) stalled_at_[w] = frame->time_s;
        frame->time_s = stalled_at_[w];
        break;
      default:
        break;
    }
    return status;
  }

  std::string Describe() const override { return "faulty " + inner_->Describe(); }

  // Frames corrupted with `fault` so far (kNaN .. kTimeStalled).
  int64_t corrupted(BodyFault fault) const { return corrupted_[static_cast<int>(fault)]; }
  // Frames of the inner source the loop never got (bursts, vanished, silent).
  int64_t withheld() const { return withheld_; }

 private:
  int WindowAt(double now_s) {
    if (stalled_at_.size() != schedule_.size()) {
      stalled_at_.assign(schedule_.size(), std::numeric_limits<double>::quiet_NaN());
    }
    for (size_t i = 0; i < schedule_.size(); ++i) {
      if (now_s >= schedule_[i].from_s && now_s < schedule_[i].to_s) return static_cast<int>(i);
    }
    return -1;
  }
  int JointIndex(const std::string& name) const {
    const auto& names = inner_->joint_names();
    for (size_t j = 0; j < names.size(); ++j) {
      if (names[j] == name) return static_cast<int>(j);
    }
    return 0;
  }

  std::unique_ptr<hal::BodySource> inner_;
  std::vector<FaultWindow> schedule_;
  std::vector<int64_t> seen_;  // frames delivered in each window so far
  std::vector<double> stalled_at_;
  std::array<int64_t, kBodyFaultCount> corrupted_{};
  int64_t withheld_ = 0;
  hal::BodyFrame scratch_;
};

}  // namespace vt::daemon::test_fixture
