// The .oni writer (vision/oni_writer.h) against OpenNI2's real file driver: what is written plays
// back frame for frame, and bad files give a clear error instead of a crash.
#include "hal/openni_depth_reader.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "test_support.h"
#include "vision/depth_image.h"
#include "vision/oni_writer.h"

namespace vt::hal {
namespace {

// `count` frames of a gradient with a moving square, so each frame differs.
std::vector<vision::DepthImage> PatternFrames(int count, int width, int height) {
  vision::DepthIntrinsics k;
  k.width = width;
  k.height = height;
  std::vector<vision::DepthImage> frames;
  for (int i = 0; i < count; ++i) {
    auto image = vision::DepthImage::Empty(k, static_cast<uint64_t>(i) * 33333);
    for (int v = 0; v < height; ++v) {
      for (int u = 0; u < width; ++u) {
        image.at(u, v) = static_cast<uint16_t>(1000 + u * 3 + v * 2 + i);
        if (u >= 10 + i && u < 30 + i && v >= 10 && v < 30) image.at(u, v) = 0;
      }
    }
    frames.push_back(std::move(image));
  }
  return frames;
}

std::vector<vision::DepthImage> ReadAll(OpenNiDepthReader* reader) {
  std::vector<vision::DepthImage> out;
  vision::DepthImage image;
  for (int guard = 0; guard < 100000; ++guard) {
    const DepthReadStatus status = reader->Read(2000, &image);
    if (status != DepthReadStatus::kFrame) break;
    out.push_back(image);
  }
  return out;
}

TEST(OpenNiDepthReader, PlaysWrittenRecordingFrameForFrame) {
  const auto dir = test::TempDir("openni_roundtrip");
  const std::string path = (dir / "pattern.oni").string();
  const auto frames = PatternFrames(12, 320, 240);
  ASSERT_TRUE(vision::WriteOniFile(path, frames, 30).ok());

  auto reader = OpenNiDepthReader::Open(path);
  ASSERT_TRUE(reader.ok()) << reader.error().Message();
  EXPECT_TRUE((*reader)->is_recording());
  EXPECT_EQ((*reader)->recording_frames(), 12);
  const auto read = ReadAll(reader->get());
  ASSERT_EQ(read.size(), frames.size());
  for (size_t i = 0; i < read.size(); ++i) {
    EXPECT_EQ(read[i].width(), 320);
    EXPECT_EQ(read[i].height(), 240);
    EXPECT_EQ(read[i].timestamp_us, frames[i].timestamp_us) << "frame " << i;
    EXPECT_TRUE(read[i].depth_mm == frames[i].depth_mm) << "frame " << i;
  }
  vision::DepthImage image;
  EXPECT_EQ((*reader)->Read(100, &image), DepthReadStatus::kEnded);
  EXPECT_EQ((*reader)->skipped_frames(), 0);
}

TEST(OpenNiDepthReader, PlaysVgaRecording) {
  const auto dir = test::TempDir("openni_vga");
  const std::string path = (dir / "vga.oni").string();
  const auto frames = PatternFrames(3, 640, 480);
  ASSERT_TRUE(vision::WriteOniFile(path, frames, 30).ok());
  auto reader = OpenNiDepthReader::Open(path);
  ASSERT_TRUE(reader.ok()) << reader.error().Message();
  const auto read = ReadAll(reader->get());
  ASSERT_EQ(read.size(), 3u);
  EXPECT_TRUE(read[2].depth_mm == frames[2].depth_mm);
}

TEST(OpenNiDepthReader, DepthToWorldUsesTheRecordedFieldOfView) {
  const auto dir = test::TempDir("openni_fov");
  const std::string path = (dir / "fov.oni").string();
  const auto frames = PatternFrames(2, 320, 240);
  ASSERT_TRUE(vision::WriteOniFile(path, frames, 30).ok());
  auto reader = OpenNiDepthReader::Open(path);
  ASSERT_TRUE(reader.ok()) << reader.error().Message();
  const vision::DepthIntrinsics k = (*reader)->intrinsics();
  EXPECT_NEAR(k.hfov_rad, frames[0].intrinsics.hfov_rad, 1e-5);
  EXPECT_NEAR(k.vfov_rad, frames[0].intrinsics.vfov_rad, 1e-5);
  for (const auto& [u, v] : {std::pair{0, 0}, {100, 50}, {319, 239}}) {
    const Eigen::Vector3d openni = (*reader)->DepthToWorld(u, v, 2000);
    const Eigen::Vector3d ours = frames[0].intrinsics.Unproject(u, v, 2.0);
    EXPECT_TRUE(test::Near(openni, ours, 2e-3)) << u << "," << v;
  }
}

TEST(OpenNiDepthReader, RefusesMissingGarbageAndTruncatedFiles) {
  const auto dir = test::TempDir("openni_bad");
  auto missing = OpenNiDepthReader::Open((dir / "missing.oni").string());
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().Message().find("missing.oni"), std::string::npos);

  const std::string garbage = (dir / "garbage.oni").string();
  {
    std::ofstream out(garbage, std::ios::binary);
    std::mt19937 rng(7);
    for (int i = 0; i < 100000; ++i) out.put(static_cast<char>(rng() & 0xff));
  }
  auto bad = OpenNiDepthReader::Open(garbage);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().Message().find("garbage.oni"), std::string::npos);

  const std::string tiny = (dir / "tiny.oni").string();
  { std::ofstream(tiny, std::ios::binary) << "NI10"; }
  EXPECT_FALSE(OpenNiDepthReader::Open(tiny).ok());

  // A good recording cut in the middle of its frames: open may succeed, but reading never
  // crashes and never yields more than was whole.
  const auto frames = PatternFrames(6, 320, 240);
  auto bytes = vision::EncodeOni(frames, 30);
  ASSERT_TRUE(bytes.ok());
  for (const double fraction : {0.1, 0.5, 0.9}) {
    const std::string cut = (dir / ("cut" + std::to_string(fraction) + ".oni")).string();
    {
      std::ofstream out(cut, std::ios::binary);
      out.write(reinterpret_cast<const char*>(bytes->data()),
                static_cast<std::streamsize>(static_cast<double>(bytes->size()) * fraction));
    }
    auto reader = OpenNiDepthReader::Open(cut);
    if (!reader.ok()) continue;
    const auto read = ReadAll(reader->get());
    EXPECT_LE(read.size(), frames.size());
    for (size_t i = 0; i < read.size(); ++i) {
      EXPECT_EQ(read[i].depth_mm.size(), frames[i].depth_mm.size());
    }
  }
}

TEST(OpenNiDepthReader, NoSensorHereSaysSo) {
  std::vector<std::string> uris;
  std::string why;
  ASSERT_TRUE(ListOpenNiDevices(&uris, &why)) << why;
  if (!uris.empty()) GTEST_SKIP() << "a sensor is attached: " << uris.front();
  auto reader = OpenNiDepthReader::Open("");
  ASSERT_FALSE(reader.ok());
  EXPECT_NE(reader.error().Message().find("sensor"), std::string::npos) << reader.error().Message();
}

}  // namespace
}  // namespace vt::hal
