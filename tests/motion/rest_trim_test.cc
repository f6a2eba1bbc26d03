// Trimming the rest around a demonstration: still stretches before and after go, the movement
// and a short margin stay, and jitter at rest does not count as movement.
#include "motion/rest_trim.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace vt::motion {
namespace {

constexpr double kFps = 30.0;

// `before` still frames, a raise and lower of `amplitude_m` over `moving` frames, `after` still
// frames; Kinect-like jitter of `jitter_m` on every frame.
std::vector<Eigen::Vector3d> Path(int before, int moving, int after, double amplitude_m,
                                  double jitter_m = 0.0) {
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, jitter_m);
  std::vector<Eigen::Vector3d> path;
  const Eigen::Vector3d rest(0.2, 0.8, 2.0);
  for (int i = 0; i < before + moving + after; ++i) {
    double lift = 0;
    if (i >= before && i < before + moving) {
      lift = amplitude_m * std::sin(M_PI * (i - before) / (moving - 1));
    }
    Eigen::Vector3d p = rest + Eigen::Vector3d(0, lift, 0);
    if (jitter_m > 0) p += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    path.push_back(p);
  }
  return path;
}

TEST(RestTrim, KeepsTheMovementAndAMarginOfRest) {
  const auto path = Path(90, 60, 120, 0.6, 0.005);
  const FrameRange range = FindActiveRange(path, kFps);
  const int margin = 9;  // 0.3 s at 30 Hz
  // The wrist passes the 6 cm threshold (10 % of 0.6 m) a few frames into the movement.
  EXPECT_GE(range.first, 90 - margin - 1);
  EXPECT_LE(range.first, 90 + 4 - margin);
  EXPECT_LE(range.last, 150 + margin);
  EXPECT_GE(range.last, 150 - 4 + margin - 1);
}

TEST(RestTrim, JitterAtRestIsNotMovement) {
  // 2 cm of jitter, below the 3 cm floor: nothing moves, nothing is cut.
  const auto still = Path(200, 0, 0, 0.0, 0.01);
  const FrameRange range = FindActiveRange(still, kFps);
  EXPECT_EQ(range.first, 0);
  EXPECT_EQ(range.last, 199);
}

TEST(RestTrim, AMotionWithoutRestKeepsEveryFrame) {
  const auto path = Path(0, 60, 0, 0.5);
  const FrameRange range = FindActiveRange(path, kFps);
  EXPECT_EQ(range.first, 0);
  EXPECT_EQ(range.last, 59);
}

TEST(RestTrim, ShortAndDegenerateInputsKeepEverything) {
  EXPECT_EQ(FindActiveRange({}, kFps).count(), 0);
  const auto path = Path(30, 30, 30, 0.5);
  EXPECT_EQ(FindActiveRange(path, 0.0).count(), 90);
}

}  // namespace
}  // namespace vt::motion
