// BVH import and export of the real CMU recording (cmu_13_29.bvh: 4593 frames, 96 channels).
#include <benchmark/benchmark.h>

#include <cstdint>
#include <filesystem>
#include <string>

#include "motion/bvh.h"
#include "test_support.h"

namespace vt::motion {
namespace {

// The whole import path: read the file from disk, parse, convert to the skeleton and clip.
void BM_BvhImportCmu(benchmark::State& state) {
  const std::string path = test::SharedData("cmu_13_29.bvh");
  std::error_code ec;
  const auto file_bytes = static_cast<int64_t>(std::filesystem::file_size(path, ec));
  for (auto _ : state) {
    Result<BvhDocument> doc = ReadBvhFile(path);
    if (!doc) {
      state.SkipWithError(doc.error().Message().c_str());
      return;
    }
    benchmark::DoNotOptimize(doc->clip.frame_count());
  }
  if (!ec) state.SetBytesProcessed(static_cast<int64_t>(state.iterations()) * file_bytes);
}
BENCHMARK(BM_BvhImportCmu)->Unit(benchmark::kMillisecond);

// Formatting the loaded recording as BVH text (Euler decomposition and number formatting).
void BM_BvhFormatCmu(benchmark::State& state) {
  Result<BvhDocument> doc = ReadBvhFile(test::SharedData("cmu_13_29.bvh"));
  if (!doc) {
    state.SkipWithError(doc.error().Message().c_str());
    return;
  }
  int64_t text_bytes = 0;
  for (auto _ : state) {
    const std::string text = FormatBvh(*doc);
    text_bytes = static_cast<int64_t>(text.size());
    benchmark::DoNotOptimize(text.data());
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations()) * text_bytes);
}
BENCHMARK(BM_BvhFormatCmu)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace vt::motion
