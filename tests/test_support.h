// Helpers shared by the tests: paths to the data they read and tolerance comparisons.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "test_paths.h"

namespace vt::test {

// A file in ../shared/data (the real recordings).
inline std::string SharedData(const std::string& name) {
  return vt::test::SharedDataDir() + "/" + name;
}
// A file in tests/data (the project's own test inputs).
inline std::string TestData(const std::string& name) {
  return vt::test::TestDataDir() + "/" + name;
}
// Every Kinect skeleton-stream CSV in ../shared/data (all *.csv but labels.csv), sorted.
inline std::vector<std::string> SharedKinectRecordings() {
  std::vector<std::string> out;
  for (const auto& entry : std::filesystem::directory_iterator(vt::test::SharedDataDir())) {
    const auto& path = entry.path();
    if (path.extension() == ".csv" && path.filename() != "labels.csv") out.push_back(path.string());
  }
  std::sort(out.begin(), out.end());
  return out;
}
// A fresh empty directory under the system's temporary directory, for files a test writes. The
// process id keeps two test binaries (say the normal and the sanitizer build, run side by side)
// out of each other's files.
inline std::filesystem::path TempDir(const std::string& name) {
  auto dir = std::filesystem::temp_directory_path() /
             ("vt_test_" + std::to_string(getpid()) + "_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline ::testing::AssertionResult Near(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                       double tolerance) {
  if ((a - b).norm() <= tolerance) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "(" << a.transpose() << ") vs (" << b.transpose()
                                       << "), distance " << (a - b).norm() << " > " << tolerance;
}
// Rotations equal up to sign, within `tolerance_rad` of angle.
inline ::testing::AssertionResult Near(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b,
                                       double tolerance_rad) {
  const double angle = a.angularDistance(b);
  if (angle <= tolerance_rad) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "rotations differ by " << angle << " rad > " << tolerance_rad;
}

}  // namespace vt::test
