// The body-part forest's file (vision/part_forest_file.h, PartForest::Parse) on arbitrary bytes.
// Each input is read twice: as it is, and "resealed", its last four bytes replaced by the checksum
// of the others, so that the fuzzer gets past the checksum to the checks of counts and indices.
// Invariants: a refusal names the file and starts with a byte offset within the input; an
// accepted forest has its counts in range, writes back exactly the bytes it was read from, and
// classifies an image (drawn from the input) with finite posteriors that sum to 1, alike through
// Classify and ClassifyPixels.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "fuzz_support.h"
#include "vision/part_forest.h"
#include "vision/part_forest_file.h"

namespace {

constexpr char kFile[] = "fuzz.forest";

void Check(const uint8_t* data, size_t size) {
  auto forest = vt::vision::PartForest::Parse(data, size, kFile);
  if (!forest.ok()) {
    vt::fuzz::CheckError(forest.error(), kFile);
    const std::string& reason = forest.error().reason;
    VT_FUZZ_CHECK(reason.rfind("byte ", 0) == 0, "no byte offset: " + reason);
    VT_FUZZ_CHECK(std::stoull(reason.substr(5)) <= size, "offset past the end: " + reason);
    VT_FUZZ_CHECK(reason.find('\n') == std::string::npos, "a reason of several lines: " + reason);
    return;
  }
  const int classes = forest->class_count();
  VT_FUZZ_CHECK(classes >= vt::vision::kPartMinClasses && classes <= vt::vision::kPartMaxClasses,
                "class count " + std::to_string(classes));
  VT_FUZZ_CHECK(forest->tree_count() >= 1 && forest->tree_count() <= vt::vision::kPartMaxTrees,
                "tree count " + std::to_string(forest->tree_count()));
  const std::vector<uint8_t> written = forest->Serialize();
  VT_FUZZ_CHECK(written.size() == size && std::memcmp(written.data(), data, size) == 0,
                "does not write back the bytes it was read from");

  // A 7x5 image of depths from the input (holes and far readings included; an odd pixel count,
  // whose last pixel the eight-at-a-time walk reads apart).
  vt::vision::DepthIntrinsics intrinsics;
  intrinsics.width = 7;
  intrinsics.height = 5;
  vt::vision::DepthImage image = vt::vision::DepthImage::Empty(intrinsics);
  for (size_t i = 0; i < image.depth_mm.size(); ++i) {
    image.depth_mm[i] =
        static_cast<uint16_t>(data[(2 * i) % size] | (data[(2 * i + 1) % size] << 8));
  }
  std::vector<int> pixels;
  for (int i = -1; i <= static_cast<int>(image.depth_mm.size()); ++i) pixels.push_back(i);
  std::vector<float> all;
  forest->ClassifyPixels(image, pixels, &all);
  VT_FUZZ_CHECK(all.size() == pixels.size() * static_cast<size_t>(classes), "posterior count");
  std::vector<float> one(static_cast<size_t>(classes));
  for (size_t p = 1; p + 1 < pixels.size(); ++p) {
    forest->Classify(image, pixels[p] % 7, pixels[p] / 7, one.data());
    VT_FUZZ_CHECK(std::memcmp(one.data(), &all[p * one.size()], one.size() * sizeof(float)) == 0,
                  "Classify and ClassifyPixels differ at pixel " + std::to_string(pixels[p]));
    float sum = 0.0f;
    for (const float probability : one) {
      VT_FUZZ_CHECK(std::isfinite(probability) && probability >= 0.0f, "a bad probability");
      sum += probability;
    }
    VT_FUZZ_CHECK(std::fabs(sum - 1.0f) < 1e-3f, "posteriors sum to " + std::to_string(sum));
  }
  // Off the image: zeros.
  for (size_t c = 0; c < one.size(); ++c) {
    VT_FUZZ_CHECK(all[c] == 0.0f && all[(pixels.size() - 1) * one.size() + c] == 0.0f,
                  "a posterior off the image");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) {
    Check(data, size);
    return 0;
  }
  // A copy, so that a read past the input is caught as one.
  std::vector<uint8_t> bytes(data, data + size);
  Check(bytes.data(), bytes.size());
  if (size > vt::vision::kPartForestChecksumBytes) {
    const size_t body = size - vt::vision::kPartForestChecksumBytes;
    const uint32_t checksum = vt::vision::PartForestChecksum(bytes.data(), body);
    for (size_t i = 0; i < 4; ++i) bytes[body + i] = static_cast<uint8_t>(checksum >> (8 * i));
    Check(bytes.data(), bytes.size());
  }
  return 0;
}
