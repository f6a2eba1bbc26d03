// The first frames of the shared KIMORE recording (kimore_es1_p1.csv), which the depth-world tests
// drive their bodies with: a short stream keeps a test quick.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>

#include "motion/skeleton_stream_csv.h"
#include "test_support.h"

namespace vt::vision::test {

// At most `frames` frames; a recording that cannot be read is a test failure and an empty stream.
inline motion::SkeletonStream KimoreFirstFrames(int frames) {
  auto stream = motion::ReadSkeletonStreamCsvFile(vt::test::SharedData("kimore_es1_p1.csv"));
  EXPECT_TRUE(stream) << stream.error().Message();
  motion::SkeletonStream out = stream ? *stream : motion::SkeletonStream{};
  const int keep = std::min(out.frame_count(), frames);
  out.times.resize(static_cast<size_t>(keep));
  out.positions.resize(static_cast<size_t>(keep) * out.joint_count());
  out.tracked.resize(static_cast<size_t>(keep) * out.joint_count());
  return out;
}

}  // namespace vt::vision::test
