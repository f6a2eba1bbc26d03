// Skeleton-stream CSV import and export on a real recording: KIMORE exercise 1 (505 frames of 25
// Kinect v2 joints, shared/data/kimore_es1_p1.csv). Each benchmark reports items/s (frames per
// second) and `per_1000_frames`, the time to import or format 1000 frames.
#include <benchmark/benchmark.h>

#include <fstream>
#include <sstream>
#include <string>

#include "motion/skeleton_stream_csv.h"
#include "test_support.h"

namespace vt::motion {
namespace {

const std::string& KimorePath() {
  static const std::string path = test::SharedData("kimore_es1_p1.csv");
  return path;
}

const std::string& KimoreText() {
  static const std::string text = [] {
    std::ifstream in(KimorePath(), std::ios::binary);
    std::stringstream buffer;
    buffer << in.rdbuf();
    return buffer.str();
  }();
  return text;
}

// Sets items/s to frames/s and `per_1000_frames` to the time per 1000 frames.
void ReportFrames(benchmark::State& state, int frames) {
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * frames);
  state.counters["per_1000_frames"] = benchmark::Counter(
      frames / 1000.0, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

// Parses the recording's text already in memory.
void BM_CsvImportPer1000FramesFromMemory(benchmark::State& state) {
  const std::string& text = KimoreText();
  int frames = 0;
  for (auto _ : state) {
    auto result = ParseSkeletonStreamCsv(text, KimorePath());
    if (!result.ok()) {
      state.SkipWithError(result.error().Message().c_str());
      return;
    }
    frames = result->frame_count();
    benchmark::DoNotOptimize(result);
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations()) *
                          static_cast<int64_t>(text.size()));
  ReportFrames(state, frames);
}
BENCHMARK(BM_CsvImportPer1000FramesFromMemory)->Unit(benchmark::kMicrosecond);

// Reads the file (from the page cache after the first iteration) and parses it.
void BM_CsvImportPer1000FramesFromDisk(benchmark::State& state) {
  int frames = 0;
  for (auto _ : state) {
    auto result = ReadSkeletonStreamCsvFile(KimorePath());
    if (!result.ok()) {
      state.SkipWithError(result.error().Message().c_str());
      return;
    }
    frames = result->frame_count();
    benchmark::DoNotOptimize(result);
  }
  ReportFrames(state, frames);
}
BENCHMARK(BM_CsvImportPer1000FramesFromDisk)->Unit(benchmark::kMicrosecond);

// Formats the parsed recording back to text.
void BM_CsvFormat(benchmark::State& state) {
  auto stream = ParseSkeletonStreamCsv(KimoreText(), KimorePath());
  if (!stream.ok()) {
    state.SkipWithError(stream.error().Message().c_str());
    return;
  }
  size_t bytes = 0;
  for (auto _ : state) {
    std::string text = FormatSkeletonStreamCsv(*stream);
    bytes = text.size();
    benchmark::DoNotOptimize(text);
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(bytes));
  ReportFrames(state, stream->frame_count());
}
BENCHMARK(BM_CsvFormat)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace vt::motion
