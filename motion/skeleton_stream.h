// A skeleton stream: tracked joint positions over time, as a depth sensor's tracker produces them
// and as the skeleton-stream CSV format (DESIGN.md, "Formats") stores them.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace vt::motion {

struct SkeletonStream {
  // Joint names (Kinect v2 names, DESIGN.md), in column order.
  std::vector<std::string> joint_names;
  // Time of each frame, seconds, strictly increasing.
  std::vector<double> times;
  // Frame-major positions, metres, sensor frame (x to the sensor's left, y up, z from the sensor
  // toward the person): positions[frame * joint_count() + joint]. Meaningless where not tracked.
  std::vector<Eigen::Vector3d> positions;
  // 1 where the joint was tracked in that frame, 0 where the file had three empty fields.
  std::vector<uint8_t> tracked;
  // `# key: value` comment lines, in file order (the format line excluded).
  std::vector<std::pair<std::string, std::string>> metadata;

  int frame_count() const { return static_cast<int>(times.size()); }
  int joint_count() const { return static_cast<int>(joint_names.size()); }
  // Column index of the joint named `name`, or -1.
  int JointIndex(std::string_view name) const;

  const Eigen::Vector3d& position(int frame, int joint) const {
    return positions[static_cast<size_t>(frame) * joint_count() + joint];
  }
  bool is_tracked(int frame, int joint) const {
    return tracked[static_cast<size_t>(frame) * joint_count() + joint] != 0;
  }

  // The value of the metadata key `key`, or an empty string.
  std::string Metadata(std::string_view key) const;
  // The nominal frame rate: the `fps` metadata when present and positive, else 1 / median frame
  // interval, else 30.
  double NominalFps() const;

  // Appends a frame; `positions` and `tracked` must have joint_count() entries.
  void AppendFrame(double time_s, const std::vector<Eigen::Vector3d>& frame_positions,
                   const std::vector<uint8_t>& frame_tracked);
};

}  // namespace vt::motion
