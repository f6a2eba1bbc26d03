#include "motion/euler.h"

#include <cmath>
#include <numbers>

namespace vt::motion {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
// Below this cosine of the middle angle the first and last axes are treated as aligned (gimbal
// lock): atan2 of matrix entries this small would lose about 1e-16 / kGimbalCos radians.
constexpr double kGimbalCos = 1e-8;

int Index(Axis axis) { return static_cast<int>(axis); }

// The rotation by `angle` radians about coordinate axis `axis` (0 = x, 1 = y, 2 = z).
Eigen::Quaterniond AxisRotation(int axis, double angle) {
  if (angle == 0.0) return Eigen::Quaterniond::Identity();  // common in BVH files: skip sin/cos
  Eigen::Quaterniond q(std::cos(0.5 * angle), 0.0, 0.0, 0.0);
  q.vec()[axis] = std::sin(0.5 * angle);
  return q;
}

double SquaredDistance(const EulerAngles& a, const EulerAngles& b) {
  return (a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
         (a[2] - b[2]) * (a[2] - b[2]);
}

// R = Ri(a) * Rj(b) * Rk(c) for distinct axes i, j, k: the Tait-Bryan case.
EulerAngles DecomposeThree(int i, int j, int k, const Eigen::Matrix3d& r,
                           const EulerAngles& reference) {
  // s is +1 for the cyclic orders (XYZ, YZX, ZXY) and -1 for the others; then
  // R(i,k) = s sin b, R(j,k) = -s sin a cos b, R(k,k) = cos a cos b,
  // R(i,j) = -s cos b sin c, R(i,i) = cos b cos c.
  const double s = (j == (i + 1) % 3) ? 1.0 : -1.0;
  const double sin_b = s * r(i, k);
  const double cos_b = std::hypot(r(i, i), r(i, j));
  const double b = std::atan2(sin_b, cos_b);
  if (cos_b < kGimbalCos) {
    // Only a combination of a and c is determined: keep a at its reference and solve for c from
    // Rk(c) = Rj(b)^T Ri(a)^T R.
    const double a = reference[0];
    const Eigen::Matrix3d m =
        (AxisRotation(i, a) * AxisRotation(j, b)).toRotationMatrix().transpose() * r;
    const int p = (k + 1) % 3;
    const int q = (k + 2) % 3;
    const double c = std::atan2(m(q, p), m(p, p));
    return {a, UnwrapAngle(b, reference[1]), UnwrapAngle(c, reference[2])};
  }
  const double a = std::atan2(-s * r(j, k), r(k, k));
  const double c = std::atan2(-s * r(i, j), r(i, i));
  const EulerAngles first = {UnwrapAngle(a, reference[0]), UnwrapAngle(b, reference[1]),
                             UnwrapAngle(c, reference[2])};
  // The other solution: (a + pi, pi - b, c + pi) gives the same rotation.
  const EulerAngles second = {UnwrapAngle(a + std::numbers::pi, reference[0]),
                              UnwrapAngle(std::numbers::pi - b, reference[1]),
                              UnwrapAngle(c + std::numbers::pi, reference[2])};
  return SquaredDistance(second, reference) < SquaredDistance(first, reference) ? second : first;
}

// R = Ri(a) * Rj(b) for distinct axes i, j. With n = e_i x e_j:
// R e_j = Ri(a) e_j = cos a e_j + sin a n and R^T e_i = Rj(-b) e_i = cos b e_i + sin b n.
EulerAngles DecomposeTwo(int i, int j, const Eigen::Matrix3d& r, const EulerAngles& reference) {
  const Eigen::Vector3d e_i = Eigen::Vector3d::Unit(i);
  const Eigen::Vector3d e_j = Eigen::Vector3d::Unit(j);
  const Eigen::Vector3d n = e_i.cross(e_j);
  const Eigen::Vector3d v = r.col(j);
  const Eigen::Vector3d w = r.row(i).transpose();
  const double a = std::atan2(v.dot(n), v.dot(e_j));
  const double b = std::atan2(w.dot(n), w.dot(e_i));
  return {UnwrapAngle(a, reference[0]), UnwrapAngle(b, reference[1]), 0.0};
}

}  // namespace

std::optional<EulerOrder> EulerOrder::Make(std::span<const Axis> axes) {
  if (axes.empty() || axes.size() > 3) return std::nullopt;
  EulerOrder order;
  order.size_ = static_cast<int>(axes.size());
  for (int i = 0; i < order.size_; ++i) {
    for (int before = 0; before < i; ++before) {
      if (axes[before] == axes[i]) return std::nullopt;
    }
    order.axes_[i] = axes[i];
  }
  return order;
}

std::string EulerOrder::Name() const {
  std::string out;
  for (int i = 0; i < size_; ++i) out += static_cast<char>('X' + Index(axes_[i]));
  return out;
}

Eigen::Quaterniond EulerToQuaternion(const EulerOrder& order, const EulerAngles& angles) {
  Eigen::Quaterniond q = AxisRotation(Index(order.axis(0)), angles[0]);
  for (int i = 1; i < order.size(); ++i) q = q * AxisRotation(Index(order.axis(i)), angles[i]);
  return q;
}

EulerAngles QuaternionToEuler(const EulerOrder& order, const Eigen::Quaterniond& rotation,
                              const EulerAngles& reference) {
  const Eigen::Quaterniond q = rotation.normalized();
  if (order.size() == 1) {
    // The twist of q about the axis: exact for a rotation about that axis.
    const int k = Index(order.axis(0));
    return {UnwrapAngle(2.0 * std::atan2(q.vec()[k], q.w()), reference[0]), 0.0, 0.0};
  }
  const Eigen::Matrix3d r = q.toRotationMatrix();
  const int i = Index(order.axis(0));
  const int j = Index(order.axis(1));
  if (order.size() == 2) return DecomposeTwo(i, j, r, reference);
  return DecomposeThree(i, j, Index(order.axis(2)), r, reference);
}

double UnwrapAngle(double angle, double reference) {
  if (!std::isfinite(angle) || !std::isfinite(reference)) return angle;
  return angle + kTwoPi * std::round((reference - angle) / kTwoPi);
}

}  // namespace vt::motion
