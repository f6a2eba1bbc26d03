// The .oni writer's own rules (the playback through OpenNI2 is tests/hal/openni_depth_reader_test).
#include "vision/oni_writer.h"

#include <gtest/gtest.h>

#include <cstring>

#include "test_support.h"

namespace vt::vision {
namespace {

std::vector<DepthImage> Frames(int count) {
  std::vector<DepthImage> out;
  for (int i = 0; i < count; ++i)
    out.push_back(DepthImage::Empty({}, static_cast<uint64_t>(i) * 33333));
  return out;
}

TEST(OniWriter, RefusesNoFramesMixedSizesBadFpsAndTimeGoingBack) {
  EXPECT_FALSE(EncodeOni({}, 30).ok());
  EXPECT_FALSE(EncodeOni(Frames(2), 0).ok());
  EXPECT_FALSE(EncodeOni(Frames(2), 500).ok());
  auto mixed = Frames(2);
  DepthIntrinsics vga;
  vga.width = 640;
  vga.height = 480;
  mixed[1] = DepthImage::Empty(vga, 40000);
  EXPECT_FALSE(EncodeOni(mixed, 30).ok());
  auto backwards = Frames(2);
  backwards[1].timestamp_us = 0;
  backwards[0].timestamp_us = 10;
  EXPECT_FALSE(EncodeOni(backwards, 30).ok());
}

TEST(OniWriter, WritesHeaderEveryFrameAndTheEndRecord) {
  auto bytes = EncodeOni(Frames(4), 30);
  ASSERT_TRUE(bytes.ok());
  ASSERT_GT(bytes->size(), 4u * 320 * 240 * 2);
  EXPECT_EQ(std::memcmp(bytes->data(), "NI10", 4), 0);
  // The last record is RECORD_END (type 0x0B), a bare 28-byte header.
  uint32_t type = 0;
  std::memcpy(&type, bytes->data() + bytes->size() - 28 + 4, 4);
  EXPECT_EQ(type, 0x0Bu);
  EXPECT_FALSE(WriteOniFile("/nonexistent-dir/x.oni", Frames(1), 30).ok());
}

}  // namespace
}  // namespace vt::vision
