#include "daemon/core/frame_plausibility.h"

#include <algorithm>
#include <cmath>

namespace vt::daemon {

std::string_view FrameFaultName(FrameFault fault) {
  switch (fault) {
    case FrameFault::kNone:
      return "none";
    case FrameFault::kWrongSize:
      return "wrong-size";
    case FrameFault::kNonFinite:
      return "non-finite";
    case FrameFault::kTimeBackwards:
      return "time-backwards";
    case FrameFault::kTimeStalled:
      return "time-stalled";
    case FrameFault::kJump:
      return "jump";
  }
  return "unknown";
}

int64_t FramePlausibility::discarded_total() const {
  int64_t total = 0;
  for (int64_t n : discarded_) total += n;
  return total;
}

std::string FramePlausibility::DescribeDiscards() const {
  if (discarded_total() == 0) return "";
  std::string text = "body frames discarded " + std::to_string(discarded_total()) + " (";
  const char* separator = "";
  for (int i = 1; i < kFrameFaultCount; ++i) {
    const auto fault = static_cast<FrameFault>(i);
    if (discarded(fault) == 0) continue;
    text += separator;
    text += FrameFaultName(fault);
    text += " " + std::to_string(discarded(fault));
    separator = ", ";
  }
  return text + ")";
}

void FramePlausibility::Reset() {
  have_time_ = false;
  std::fill(seen_.begin(), seen_.end(), 0);
  candidate_run_ = 0;
}

bool FramePlausibility::Agree(const hal::BodyFrame& from, const hal::BodyFrame& to) {
  if (from.positions.size() != to.positions.size() || from.tracked.size() != to.tracked.size()) {
    return false;
  }
  const double step_s = std::max(to.time_s - from.time_s, kMinStepS);
  for (size_t j = 0; j < to.positions.size(); ++j) {
    if (from.tracked[j] == 0 || to.tracked[j] == 0) continue;
    if ((to.positions[j] - from.positions[j]).norm() > kMaxJointSpeedMps * step_s) return false;
  }
  return true;
}

FrameFault FramePlausibility::Check(const hal::BodyFrame& frame) {
  auto discard = [this](FrameFault fault) {
    ++discarded_[static_cast<int>(fault)];
    return fault;
  };
  const size_t joints = frame.positions.size();
  if (frame.tracked.size() != joints) return discard(FrameFault::kWrongSize);
  if (joints != seen_.size()) {
    // Another source: nothing to compare with.
    last_position_.assign(joints, Eigen::Vector3d::Zero());
    last_seen_s_.assign(joints, 0.0);
    seen_.assign(joints, 0);
    have_time_ = false;
  }
  if (!std::isfinite(frame.time_s)) return discard(FrameFault::kNonFinite);
  for (size_t j = 0; j < joints; ++j) {
    if (frame.tracked[j] != 0 && !frame.positions[j].allFinite()) {
      return discard(FrameFault::kNonFinite);
    }
  }
  if (have_time_) {
    if (frame.time_s <= last_time_s_ - kClockResetS) {
      Reset();  // the source's clock started over: accepted below
    } else if (frame.time_s < last_time_s_) {
      return discard(FrameFault::kTimeBackwards);
    } else if (frame.time_s == last_time_s_) {
      return discard(FrameFault::kTimeStalled);
    }
  }
  bool jump = false;
  for (size_t j = 0; j < joints && !jump; ++j) {
    if (frame.tracked[j] == 0 || seen_[j] == 0) continue;
    const double step_s = std::max(frame.time_s - last_seen_s_[j], kMinStepS);
    jump = (frame.positions[j] - last_position_[j]).norm() > kMaxJointSpeedMps * step_s;
  }
  if (jump) {
    candidate_run_ = candidate_run_ > 0 && Agree(candidate_, frame) ? candidate_run_ + 1 : 1;
    if (candidate_run_ < kRelockFrames) {
      candidate_ = frame;  // copies into the same buffers after the first time
      return discard(FrameFault::kJump);
    }
  }
  Accept(frame);
  return FrameFault::kNone;
}

void FramePlausibility::Accept(const hal::BodyFrame& frame) {
  ++accepted_;
  candidate_run_ = 0;
  have_time_ = true;
  last_time_s_ = frame.time_s;
  for (size_t j = 0; j < frame.positions.size(); ++j) {
    if (frame.tracked[j] == 0) continue;
    last_position_[j] = frame.positions[j];
    last_seen_s_[j] = frame.time_s;
    seen_[j] = 1;
  }
}

}  // namespace vt::daemon
