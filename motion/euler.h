// Euler angles in any of BVH's rotation orders, to and from unit quaternions.
//
// An order lists one to three distinct axes, outermost first, as a BVH CHANNELS line lists its
// rotation channels: the order (Z, Y, X) with angles (a, b, c) is R = Rz(a) * Ry(b) * Rx(c).
// Angles are radians here; the BVH reader and writer convert from and to the file's degrees.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>

namespace vt::motion {

// A coordinate axis of a rotation channel.
enum class Axis : std::uint8_t { kX = 0, kY = 1, kZ = 2 };

// One to three distinct axes, outermost (first listed) first. Build it with Make(), which
// rejects an empty list, more than three axes and a repeated axis (proper Euler orders such as
// ZXZ are not supported).
class EulerOrder {
 public:
  // The order (Z, Y, X), BVH's most common one.
  EulerOrder() : axes_{Axis::kZ, Axis::kY, Axis::kX}, size_(3) {}

  // The order listing `axes`, or nullopt when it is empty, longer than 3 or repeats an axis.
  static std::optional<EulerOrder> Make(std::span<const Axis> axes);

  // Number of axes, 1 to 3.
  int size() const { return size_; }
  // The i-th axis, 0 <= i < size().
  Axis axis(int i) const { return axes_[i]; }
  // "ZYX", "ZX", "Y": the axes' letters in order.
  std::string Name() const;

 private:
  std::array<Axis, 3> axes_;
  int size_;
};

// Euler angles in radians, one per axis of an order; entries past the order's size are ignored
// (and returned as 0).
using EulerAngles = std::array<double, 3>;

// R = R(axis 0, angles[0]) * R(axis 1, angles[1]) * R(axis 2, angles[2]), for the order's axes.
Eigen::Quaterniond EulerToQuaternion(const EulerOrder& order, const EulerAngles& angles);

// Angles of `rotation` (unit quaternion) in `order`, chosen among the valid solutions as the one
// closest to `reference` (e.g. the previous frame's angles): for three axes, the two Tait-Bryan
// solutions, each angle shifted by the multiple of 2*pi nearest the reference angle, the pair
// with the smaller squared distance winning; at gimbal lock (middle angle +-pi/2) the first
// angle keeps its reference value. So continuous motion gives continuous angles, not wrapped to
// (-pi, pi]. For one or two axes the result is exact when `rotation` is a rotation of that form;
// otherwise it is an approximation (the components about the missing axes are dropped).
EulerAngles QuaternionToEuler(const EulerOrder& order, const Eigen::Quaterniond& rotation,
                              const EulerAngles& reference = {0.0, 0.0, 0.0});

// `angle` shifted by the multiple of 2*pi that brings it closest to `reference`, radians.
double UnwrapAngle(double angle, double reference);

}  // namespace vt::motion
