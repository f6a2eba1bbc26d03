// The One Euro filter of the depth tracker's joints: less jitter at rest, little lag in motion.
#include "vision/depth_joint_filter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace vt::vision {
namespace {

constexpr double kDt = 1.0 / 30.0;

TEST(OneEuroPointFilter, FirstFramePassesThrough) {
  OneEuroPointFilter filter(1);
  Eigen::Vector3d p(0.1, 0.2, 2.0);
  filter.Filter(kDt, &p);
  EXPECT_EQ(p, Eigen::Vector3d(0.1, 0.2, 2.0));
}

TEST(OneEuroPointFilter, ReducesJitterOfAStillPoint) {
  OneEuroPointFilter filter(1);
  std::mt19937 rng(1);
  std::normal_distribution<double> noise(0.0, 0.005);  // 5 mm, a depth fit's jitter.
  double raw2 = 0.0, filtered2 = 0.0;
  for (int f = 0; f < 300; ++f) {
    const Eigen::Vector3d raw(noise(rng), noise(rng), 2.0 + noise(rng));
    Eigen::Vector3d p = raw;
    filter.Filter(kDt, &p);
    if (f < 30) continue;
    raw2 += (raw - Eigen::Vector3d(0, 0, 2)).squaredNorm();
    filtered2 += (p - Eigen::Vector3d(0, 0, 2)).squaredNorm();
  }
  EXPECT_LT(std::sqrt(filtered2 / raw2), 0.7);
}

TEST(OneEuroPointFilter, FollowsAFastMoveWithLittleLag) {
  OneEuroPointFilter filter(1);
  // A wrist raised at 1.5 m/s (5 cm a frame), the speed of the recordings' arm raises.
  Eigen::Vector3d p;
  for (int f = 0; f < 20; ++f) {
    p = Eigen::Vector3d(0.0, 0.05 * f, 2.0);
    filter.Filter(kDt, &p);
  }
  EXPECT_NEAR(p.y(), 0.05 * 19, 0.015);
  filter.Reset();
  Eigen::Vector3d q(1.0, 1.0, 1.0);
  filter.Filter(kDt, &q);
  EXPECT_EQ(q, Eigen::Vector3d(1.0, 1.0, 1.0));
}

}  // namespace
}  // namespace vt::vision
