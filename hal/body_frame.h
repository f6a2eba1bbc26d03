// One captured body: joint positions and per-joint tracking state at one instant, as a body
// source (hal/body_source.h) delivers it to the daemon's loop.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace vt::hal {

struct BodyFrame {
  // When the frame was captured, seconds, in the source's own clock (for a replay, the
  // recording's `t`, continuing past its end when it loops).
  double time_s = 0.0;
  // Joint positions, metres, in the sensor frame of DESIGN.md (x to the sensor's left, y up,
  // z from the sensor toward the person); positions[j] is joint j of the source's joint_names().
  // Meaningless where tracked[j] is 0.
  std::vector<Eigen::Vector3d> positions;
  // 1 where joint j was tracked in this frame, 0 where it was not; same order and size as
  // `positions`.
  std::vector<uint8_t> tracked;
};

}  // namespace vt::hal
