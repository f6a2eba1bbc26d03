#include "vision/recovery_event.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "motion/kinect_joints.h"

namespace vt::vision {

namespace kinect = motion::kinect;

std::string_view RecoveryEventName(RecoveryEvent event) {
  return event == RecoveryEvent::kLeave ? "leave" : "occlude";
}

std::optional<RecoveryEvent> RecoveryEventFromName(std::string_view name) {
  if (name == "leave") return RecoveryEvent::kLeave;
  if (name == "occlude") return RecoveryEvent::kArmOccluded;
  return std::nullopt;
}

RecoveryWindow RecoveryWindowFor(int frame_count, double fps) {
  const int length = static_cast<int>(std::lround(kRecoveryEventSeconds * fps));
  const int settle = static_cast<int>(std::lround(kRecoverySettleSeconds * fps));
  const int first = std::max(settle, (frame_count - length) / 3);
  if (length <= 0 || first + length + settle > frame_count) return {};
  return {first, first + length};
}

void RemovePerson(const IdealDepth& ideal, DepthImage* image) {
  constexpr int kEdgePx = 2;
  const int w = image->width(), h = image->height();
  if (ideal.width() != w || ideal.height() != h) return;
  // Marked first, then cleared, so the dilation reads the labels and not the cleared image.
  std::vector<uint8_t> clear(static_cast<size_t>(w) * h, 0);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      if (ideal.label[ideal.index(u, v)] != SurfaceLabel::kPerson) continue;
      for (int dv = -kEdgePx; dv <= kEdgePx; ++dv) {
        for (int du = -kEdgePx; du <= kEdgePx; ++du) {
          const int x = u + du, y = v + dv;
          if (x >= 0 && x < w && y >= 0 && y < h) clear[static_cast<size_t>(y) * w + x] = 1;
        }
      }
    }
  }
  for (size_t i = 0; i < clear.size(); ++i) {
    if (clear[i]) image->depth_mm[i] = 0;
  }
}

void OccludeRightArm(const KinectFrame& truth, DepthImage* image) {
  const int joints[] = {kinect::kShoulderRight, kinect::kElbowRight, kinect::kWristRight,
                        kinect::kHandRight};
  double nearest_z = INFINITY;
  double u0 = INFINITY, u1 = -INFINITY, v0 = INFINITY, v1 = -INFINITY;
  for (int joint : joints) {
    const auto& point = truth[static_cast<size_t>(joint)];
    if (!point || !(point->z() > 0.3)) return;
    nearest_z = std::min(nearest_z, point->z());
    const Eigen::Vector2d pixel = image->intrinsics.Project(*point);
    u0 = std::min(u0, pixel.x());
    u1 = std::max(u1, pixel.x());
    v0 = std::min(v0, pixel.y());
    v1 = std::max(v1, pixel.y());
  }
  const double board_z = std::max(0.5, nearest_z - kOccluderGapM);
  // The margin in pixels at the arm's depth, so the board hides the same arm at any resolution.
  const double margin_u =
      kOccluderMarginM / (image->intrinsics.XzFactor() * nearest_z) * image->width();
  const double margin_v =
      kOccluderMarginM / (image->intrinsics.YzFactor() * nearest_z) * image->height();
  const int first_u = std::max(0, static_cast<int>(std::floor(u0 - margin_u)));
  const int last_u = std::min(image->width() - 1, static_cast<int>(std::ceil(u1 + margin_u)));
  const int first_v = std::max(0, static_cast<int>(std::floor(v0 - margin_v)));
  const int last_v = std::min(image->height() - 1, static_cast<int>(std::ceil(v1 + margin_v)));
  const auto board_mm = static_cast<uint16_t>(std::lround(board_z * 1000.0));
  for (int v = first_v; v <= last_v; ++v) {
    for (int u = first_u; u <= last_u; ++u) image->at(u, v) = board_mm;
  }
}

}  // namespace vt::vision
