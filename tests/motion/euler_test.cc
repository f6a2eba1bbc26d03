#include "motion/euler.h"

#include <gtest/gtest.h>

#include <array>
#include <numbers>
#include <vector>

#include "test_support.h"

namespace vt::motion {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

EulerOrder Order(std::initializer_list<Axis> axes) {
  const std::vector<Axis> list(axes);
  return EulerOrder::Make(list).value();
}

Eigen::Quaterniond About(const Eigen::Vector3d& axis, double degrees) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(degrees * kDeg, axis));
}

// All 6 orders of three distinct axes.
std::vector<EulerOrder> ThreeAxisOrders() {
  using enum Axis;
  return {Order({kX, kY, kZ}), Order({kX, kZ, kY}), Order({kY, kX, kZ}),
          Order({kY, kZ, kX}), Order({kZ, kX, kY}), Order({kZ, kY, kX})};
}

Eigen::Vector3d UnitOf(Axis axis) { return Eigen::Vector3d::Unit(static_cast<int>(axis)); }

TEST(EulerOrder, RejectsEmptyLongAndRepeatedAxes) {
  using enum Axis;
  EXPECT_FALSE(EulerOrder::Make(std::vector<Axis>{}).has_value());
  EXPECT_FALSE(EulerOrder::Make(std::vector<Axis>{kX, kY, kZ, kX}).has_value());
  EXPECT_FALSE(EulerOrder::Make(std::vector<Axis>{kZ, kX, kZ}).has_value());
  EXPECT_FALSE(EulerOrder::Make(std::vector<Axis>{kY, kY}).has_value());
  EXPECT_EQ(Order({kZ, kX}).Name(), "ZX");
  EXPECT_EQ(Order({kY, kX, kZ}).Name(), "YXZ");
}

TEST(EulerToQuaternion, ComposesFirstListedAxisOutermost) {
  using enum Axis;
  const EulerAngles angles = {30 * kDeg, -50 * kDeg, 70 * kDeg};
  const Eigen::Quaterniond expected = About(Eigen::Vector3d::UnitZ(), 30) *
                                      About(Eigen::Vector3d::UnitY(), -50) *
                                      About(Eigen::Vector3d::UnitX(), 70);
  EXPECT_TRUE(test::Near(EulerToQuaternion(Order({kZ, kY, kX}), angles), expected, 1e-12));
  // The order matters: XYZ with the same numbers is another rotation.
  EXPECT_FALSE(test::Near(EulerToQuaternion(Order({kX, kY, kZ}), angles), expected, 1e-3));
}

TEST(EulerFromQuaternion, RoundTripsAllSixOrders) {
  const std::vector<EulerAngles> samples = {
      {10 * kDeg, 20 * kDeg, 30 * kDeg},    {-170 * kDeg, 80 * kDeg, 95 * kDeg},
      {45 * kDeg, -89 * kDeg, -135 * kDeg}, {0.0, 0.0, 0.0},
      {179 * kDeg, -1 * kDeg, 2 * kDeg},    {-60 * kDeg, 33 * kDeg, -120 * kDeg}};
  for (const EulerOrder& order : ThreeAxisOrders()) {
    for (const EulerAngles& angles : samples) {
      const Eigen::Quaterniond q = EulerToQuaternion(order, angles);
      // With the true angles as reference the decomposition gives them back exactly.
      const EulerAngles back = QuaternionToEuler(order, q, angles);
      for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(back[i], angles[i], 1e-9) << order.Name() << " angle " << i;
      }
      // With a zero reference it may pick the other solution, but the rotation is the same.
      const EulerAngles any = QuaternionToEuler(order, q);
      EXPECT_TRUE(test::Near(EulerToQuaternion(order, any), q, 1e-9)) << order.Name();
    }
  }
}

TEST(EulerFromQuaternion, RoundTripsOneAndTwoAxisSubsets) {
  using enum Axis;
  for (const Axis axis : {kX, kY, kZ}) {
    const EulerOrder order = Order({axis});
    const EulerAngles angles = {-123 * kDeg, 0.0, 0.0};
    const EulerAngles back = QuaternionToEuler(order, EulerToQuaternion(order, angles));
    EXPECT_NEAR(back[0], angles[0], 1e-12) << order.Name();
    EXPECT_TRUE(test::Near(EulerToQuaternion(order, angles), About(UnitOf(axis), -123), 1e-12));
  }
  for (const Axis first : {kX, kY, kZ}) {
    for (const Axis second : {kX, kY, kZ}) {
      if (first == second) continue;
      const EulerOrder order = Order({first, second});
      for (const EulerAngles& angles :
           {EulerAngles{30 * kDeg, -75 * kDeg, 0.0}, EulerAngles{-150 * kDeg, 120 * kDeg, 0.0}}) {
        const Eigen::Quaterniond q = EulerToQuaternion(order, angles);
        EXPECT_TRUE(test::Near(
            q, About(UnitOf(first), angles[0] / kDeg) * About(UnitOf(second), angles[1] / kDeg),
            1e-12));
        const EulerAngles back = QuaternionToEuler(order, q);
        EXPECT_NEAR(back[0], angles[0], 1e-9) << order.Name();
        EXPECT_NEAR(back[1], angles[1], 1e-9) << order.Name();
        EXPECT_EQ(back[2], 0.0);
      }
    }
  }
}

TEST(EulerFromQuaternion, ContinuesPast180InsteadOfWrapping) {
  using enum Axis;
  const EulerOrder order = Order({kZ, kY, kX});
  // 179 degrees then 181 degrees about Z: the second decodes as 181, not -179.
  const EulerAngles previous = {179 * kDeg, 10 * kDeg, -20 * kDeg};
  const EulerAngles next = {181 * kDeg, 10 * kDeg, -20 * kDeg};
  const EulerAngles back = QuaternionToEuler(order, EulerToQuaternion(order, next), previous);
  EXPECT_NEAR(back[0] / kDeg, 181.0, 1e-9);
  EXPECT_NEAR(back[1] / kDeg, 10.0, 1e-9);
  EXPECT_NEAR(back[2] / kDeg, -20.0, 1e-9);
  // Without the reference the same rotation reads as -179.
  EXPECT_NEAR(QuaternionToEuler(order, EulerToQuaternion(order, next))[0] / kDeg, -179.0, 1e-9);
  // One-axis orders unwrap too, several turns away.
  const EulerOrder x_only = Order({kX});
  EXPECT_NEAR(QuaternionToEuler(x_only, About(Eigen::Vector3d::UnitX(), 5), {722 * kDeg})[0] / kDeg,
              725.0, 1e-9);
}

TEST(EulerFromQuaternion, PicksTheTaitBryanSolutionNearestTheReference) {
  using enum Axis;
  const EulerOrder order = Order({kX, kY, kZ});
  // (20, 100, -30) and (-160, 80, 150) are the same rotation.
  const Eigen::Quaterniond q = EulerToQuaternion(order, {20 * kDeg, 100 * kDeg, -30 * kDeg});
  const EulerAngles near_zero = QuaternionToEuler(order, q);
  EXPECT_NEAR(near_zero[0] / kDeg, 20.0, 1e-9);
  EXPECT_NEAR(near_zero[1] / kDeg, 100.0, 1e-9);
  EXPECT_NEAR(near_zero[2] / kDeg, -30.0, 1e-9);
  const EulerAngles near_other = QuaternionToEuler(order, q, {-150 * kDeg, 85 * kDeg, 140 * kDeg});
  EXPECT_NEAR(near_other[0] / kDeg, -160.0, 1e-9);
  EXPECT_NEAR(near_other[1] / kDeg, 80.0, 1e-9);
  EXPECT_NEAR(near_other[2] / kDeg, 150.0, 1e-9);
}

TEST(EulerFromQuaternion, KeepsFirstAngleAtGimbalLock) {
  using enum Axis;
  for (const EulerOrder& order : ThreeAxisOrders()) {
    const EulerAngles angles = {40 * kDeg, 90 * kDeg, 15 * kDeg};
    const Eigen::Quaterniond q = EulerToQuaternion(order, angles);
    const EulerAngles reference = {10 * kDeg, 85 * kDeg, 0.0};
    const EulerAngles back = QuaternionToEuler(order, q, reference);
    EXPECT_TRUE(test::Near(EulerToQuaternion(order, back), q, 1e-7)) << order.Name();
    EXPECT_NEAR(back[1] / kDeg, 90.0, 1e-6) << order.Name();
  }
}

TEST(EulerFromQuaternion, ContinuousMotionGivesContinuousAngles) {
  // Two full turns about each order's first axis while the other two angles swing: with the
  // previous frame as reference every frame decodes to the angles it was built from, 720
  // degrees and all.
  for (const EulerOrder& order : ThreeAxisOrders()) {
    EulerAngles previous = {0.0, 0.0, 0.0};
    for (int frame = 0; frame <= 240; ++frame) {
      const double t = 3.0 * frame * kDeg;
      const EulerAngles truth = {t, 40 * kDeg * std::sin(t), 25 * kDeg * std::cos(2 * t)};
      const EulerAngles angles =
          QuaternionToEuler(order, EulerToQuaternion(order, truth), previous);
      for (int i = 0; i < 3; ++i) {
        ASSERT_NEAR(angles[i], truth[i], 1e-9) << order.Name() << " frame " << frame;
      }
      previous = angles;
    }
  }
}

TEST(EulerUnwrap, ShiftsByWholeTurnsTowardTheReference) {
  EXPECT_NEAR(UnwrapAngle(-179 * kDeg, 179 * kDeg) / kDeg, 181.0, 1e-9);
  EXPECT_NEAR(UnwrapAngle(10 * kDeg, -700 * kDeg) / kDeg, -710.0, 1e-9);
  EXPECT_NEAR(UnwrapAngle(10 * kDeg, 0.0) / kDeg, 10.0, 1e-12);
}

}  // namespace
}  // namespace vt::motion
