// Our own check of .oni recordings (vision/oni_file_check.h): what vision/oni_writer writes passes
// and plays through OpenNI2; truncated, garbage, wrong-version and wrong-size files are refused
// with the file and the byte offset, and the depth reader refuses them before OpenNI2 sees them.
#include "vision/oni_file_check.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include "hal/openni_depth_reader.h"
#include "test_support.h"
#include "vision/depth_image.h"
#include "vision/oni_writer.h"

namespace vt::vision {
namespace {

std::vector<DepthImage> Frames(int count, int width, int height) {
  DepthIntrinsics k;
  k.width = width;
  k.height = height;
  std::vector<DepthImage> frames;
  for (int i = 0; i < count; ++i) {
    auto image = DepthImage::Empty(k, static_cast<uint64_t>(i) * 33333);
    for (auto& depth : image.depth_mm) depth = static_cast<uint16_t>(1500 + i);
    frames.push_back(std::move(image));
  }
  return frames;
}

std::vector<uint8_t> Encoded(int count = 3, int width = 32, int height = 24) {
  auto bytes = EncodeOni(Frames(count, width, height), 30);
  EXPECT_TRUE(bytes.ok());
  return bytes.ok() ? *bytes : std::vector<uint8_t>{};
}

std::string WriteBytes(const std::filesystem::path& dir, const std::string& name,
                       const std::vector<uint8_t>& bytes) {
  const std::string path = (dir / name).string();
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
  return path;
}

// The offset of the first byte after `name`'s NUL in `bytes` (a property's size field).
size_t AfterName(const std::vector<uint8_t>& bytes, const std::string& name) {
  const std::string needle = name + '\0';
  const auto it = std::search(bytes.begin(), bytes.end(), needle.begin(), needle.end());
  EXPECT_NE(it, bytes.end()) << name;
  return static_cast<size_t>(it - bytes.begin()) + needle.size();
}

// Refused by CheckOniBytes with a reason holding `reason` and the byte offset `offset`.
::testing::AssertionResult Refused(const std::vector<uint8_t>& bytes, const std::string& reason,
                                   size_t offset) {
  const auto result = CheckOniBytes(bytes, "bad.oni");
  if (result.ok()) return ::testing::AssertionFailure() << "accepted";
  const std::string message = result.error().Message();
  const std::string at = "bad.oni: byte " + std::to_string(offset);
  if (message.rfind(at, 0) != 0 || message.find(reason) == std::string::npos) {
    return ::testing::AssertionFailure()
           << message << " (wanted '" << at << "' and '" << reason << "')";
  }
  return ::testing::AssertionSuccess();
}

TEST(OniFileCheck, WrittenRecordingPassesAndPlays) {
  const auto dir = test::TempDir("oni_check_valid");
  const auto frames = Frames(4, 64, 48);
  const std::string path = (dir / "valid.oni").string();
  ASSERT_TRUE(WriteOniFile(path, frames, 30).ok());
  const auto summary = CheckOniFile(path);
  ASSERT_TRUE(summary.ok()) << summary.error().Message();
  EXPECT_EQ(summary->width, 64);
  EXPECT_EQ(summary->height, 48);
  EXPECT_EQ(summary->fps, 30);
  EXPECT_EQ(summary->frames, 4);
  EXPECT_EQ(summary->bytes, std::filesystem::file_size(path));
  auto bytes = EncodeOni(frames, 30);
  ASSERT_TRUE(bytes.ok());
  EXPECT_TRUE(CheckOniBytes(*bytes, "valid.oni").ok());

  auto reader = hal::OpenNiDepthReader::Open(path);
  ASSERT_TRUE(reader.ok()) << reader.error().Message();
  DepthImage image;
  int played = 0;
  while ((*reader)->Read(2000, &image) == hal::DepthReadStatus::kFrame) ++played;
  EXPECT_EQ(played, 4);
}

TEST(OniFileCheck, RefusesEveryTruncationWithItsOffset) {
  const auto bytes = Encoded();
  for (size_t cut = 0; cut < bytes.size(); cut += 97) {
    const std::vector<uint8_t> head(bytes.begin(), bytes.begin() + static_cast<ptrdiff_t>(cut));
    const auto result = CheckOniBytes(head, "cut.oni");
    ASSERT_FALSE(result.ok()) << "cut at " << cut;
    EXPECT_EQ(result.error().file, "cut.oni");
    EXPECT_EQ(result.error().reason.rfind("byte ", 0), 0u) << result.error().reason;
  }
  EXPECT_TRUE(Refused({bytes.begin(), bytes.begin() + 10}, "shorter than the 24-byte header", 0));
  // Cut inside the first record's fields (its header is whole at 60 bytes).
  EXPECT_TRUE(Refused({bytes.begin(), bytes.begin() + 60}, "runs past the end of the file", 24));
}

TEST(OniFileCheck, RefusesGarbageAndTrailingBytes) {
  std::vector<uint8_t> garbage(5000);
  std::mt19937 rng(3);
  for (auto& byte : garbage) byte = static_cast<uint8_t>(rng() & 0xff);
  EXPECT_TRUE(Refused(garbage, "not an OpenNI2 recording", 0));
  auto bytes = Encoded();
  const size_t size = bytes.size();
  bytes.push_back(0);
  EXPECT_TRUE(Refused(bytes, "1 bytes after the end record", size));
}

TEST(OniFileCheck, RefusesOtherVersions) {
  auto bytes = Encoded();
  bytes[6] = 0;  // 1.0.0.0: the older 32-bit layout.
  EXPECT_TRUE(Refused(bytes, "unsupported version 1.0.0.0", 4));
  bytes[6] = 2;
  EXPECT_TRUE(Refused(bytes, "unsupported version 1.0.2.0", 4));
}

TEST(OniFileCheck, RefusesFramesOfAnotherSizeThanTheVideoMode) {
  auto bytes = Encoded(3, 32, 24);
  // The first new-data record: its magic and type 0x0A; its payload size is 16 bytes in.
  const uint8_t header[] = {'N', 'I', 'R', 0, 0x0A, 0, 0, 0};
  const auto it = std::search(bytes.begin(), bytes.end(), std::begin(header), std::end(header));
  ASSERT_NE(it, bytes.end());
  const size_t frame_at = static_cast<size_t>(it - bytes.begin());
  const uint32_t payload = 1000;
  std::memcpy(bytes.data() + frame_at + 16, &payload, sizeof payload);
  EXPECT_TRUE(Refused(bytes, "(new data): payload is 1000 bytes, a 32x24 depth frame is 1536",
                      frame_at + 16));
}

TEST(OniFileCheck, RefusesOversizedRecordsAndMissingCropping) {
  auto bytes = Encoded();
  auto huge = bytes;
  const uint32_t fields = 0x7fffffff;
  std::memcpy(huge.data() + 24 + 12, &fields, sizeof fields);
  EXPECT_TRUE(Refused(huge, "record 0 (node added): fields size 2147483647 is outside", 36));

  auto no_cropping = bytes;
  no_cropping[AfterName(bytes, "xnCropping") - 2] = 'X';  // "xnCroppinX": some other property.
  EXPECT_FALSE(CheckOniBytes(no_cropping, "bad.oni").ok());
  EXPECT_NE(CheckOniBytes(no_cropping, "bad.oni").error().reason.find("no cropping record"),
            std::string::npos);

  auto many_nodes = bytes;
  many_nodes[20] = 200;  // The header's max node id.
  EXPECT_TRUE(Refused(many_nodes, "max node id 200 is above 64", 20));
}

TEST(OniFileCheck, DepthReaderRefusesABadFileWithTheCheckersReason) {
  const auto dir = test::TempDir("oni_check_reader");
  auto bytes = Encoded();
  bytes.resize(bytes.size() / 2);
  const std::string path = WriteBytes(dir, "half.oni", bytes);
  const auto reader = hal::OpenNiDepthReader::Open(path);
  ASSERT_FALSE(reader.ok());
  EXPECT_EQ(reader.error().file, path);
  EXPECT_EQ(reader.error().reason.rfind("byte ", 0), 0u) << reader.error().reason;
  EXPECT_FALSE(CheckOniFile((dir / "missing.oni").string()).ok());
}

}  // namespace
}  // namespace vt::vision
