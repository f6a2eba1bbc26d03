// The renderer's cost on each GL back end: ms per 1280x720 frame with both characters, a
// correction arrow, a highlight and four lines of text (issue #6 goal: <= 6 ms), drawn as human
// bodies (issue #20) and as capsules in the same run; the cost of posing the two avatars; the
// start-up time to the first frame (bodies loaded); the process's resident memory after drawing.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "motion/forward_kinematics.h"
#include "motion/motion_file.h"
#include "render/avatar.h"
#include "render/exercise_scene.h"
#include "render/png_io.h"
#include "render/renderer.h"
#include "test_paths.h"
#include "test_support.h"

namespace vt::render {
namespace {

// Resident set size of this process, MiB (from /proc/self/statm).
double ResidentMiB() {
  std::ifstream statm("/proc/self/statm");
  long pages = 0, resident = 0;
  statm >> pages >> resident;
  return static_cast<double>(resident) * static_cast<double>(sysconf(_SC_PAGESIZE)) /
         (1024.0 * 1024.0);
}

// The apex frame of a real shoulder abduction: therapist from the fitted skeleton, patient
// from the tracked joints 14 frames earlier (arm lower), an arrow and a highlight.
struct BenchTick {
  motion::MotionFile file;
  motion::ModelPose pose;
  std::vector<std::string> names;
  std::vector<Eigen::Vector3d> positions;
  std::vector<uint8_t> tracked;
  std::vector<std::string> violated{"ElbowLeft", "ElbowRight"};
  Scene scene;        // capsules
  Scene human_scene;  // human bodies
  ExerciseFrame frame;
};

std::string BodiesDir() { return test::ConfigDir() + "/bodies"; }

Avatar LoadAvatar(std::string_view name, const AvatarLook& look) {
  auto avatar = Avatar::LoadNamed(BodiesDir(), name, look);
  if (!avatar) {
    std::fprintf(stderr, "%s\n", avatar.error().Message().c_str());
    std::abort();
  }
  return std::move(*avatar);
}

// The default pair: the therapist female_average, the patient male_average.
struct Avatars {
  Avatar therapist = LoadAvatar(kDefaultTherapistBody, TherapistLook(SkinTone::kMediumLight));
  Avatar patient = LoadAvatar(kDefaultPatientBody, PatientLook(SkinTone::kMedium));
};

Avatars& SharedAvatars() {
  static Avatars* avatars = new Avatars;
  return *avatars;
}

const BenchTick& Tick() {
  static BenchTick* tick = [] {
    auto file = motion::ReadMotionFile(test::SharedData("uiprmd_m07_s01_e01_correct.csv"));
    if (!file.ok()) {
      std::fprintf(stderr, "%s\n", file.error().Message().c_str());
      std::abort();
    }
    auto* t = new BenchTick;
    t->file = std::move(file.value());
    motion::LocalPose local;
    t->file.document.clip.FramePose(34, &local);
    motion::LocalToModel(t->file.document.skeleton, local, &t->pose);
    const motion::SkeletonStream& stream = *t->file.stream;
    t->names = stream.joint_names;
    for (int j = 0; j < stream.joint_count(); ++j) {
      t->positions.push_back(stream.position(20, j));
      t->tracked.push_back(stream.is_tracked(20, j) ? 1 : 0);
    }
    ExerciseFrame frame;
    frame.therapist_skeleton = &t->file.document.skeleton;
    frame.therapist_pose = &t->pose;
    frame.patient_joint_names = t->names;
    frame.patient_positions = t->positions;
    frame.patient_tracked = t->tracked;
    frame.violated_joints = t->violated;
    frame.arrow = CorrectionArrow{"WristLeft", Eigen::Vector3d::UnitY(), 0.25};
    frame.instruction = "Raise your arm higher";
    frame.repetition = "Repetition 3 of 10";
    frame.score = "Score 72";
    frame.score_detail = "Wrist 25 cm below the target";
    t->scene = BuildExerciseScene(frame);
    t->frame = frame;
    t->frame.therapist_avatar = &SharedAvatars().therapist;
    t->frame.patient_avatar = &SharedAvatars().patient;
    t->human_scene = BuildExerciseScene(t->frame);
    return t;
  }();
  return *tick;
}

RendererOptions Options(GlBackend backend, int samples) {
  RendererOptions options;
  options.context.backend = backend;
  options.samples = samples;
  return options;
}

// Args: MSAA samples, then the figures (0: capsules, 1: human bodies).
void DrawFrame(benchmark::State& state, GlBackend backend) {
  const BenchTick& tick = Tick();
  const Scene& scene = state.range(1) == 1 ? tick.human_scene : tick.scene;
  auto renderer = Renderer::TryCreate(Options(backend, static_cast<int>(state.range(0))));
  if (!renderer.ok()) {
    state.SkipWithError(renderer.error().reason.c_str());
    return;
  }
  Image image;
  if (!renderer->Draw(scene, &image).ok()) {  // the first frame builds the glyph atlases
    state.SkipWithError("first frame failed");
    return;
  }
  for (auto _ : state) {
    auto drawn = renderer->Draw(scene, &image);
    benchmark::DoNotOptimize(image.rgba.data());
    if (!drawn.ok()) state.SkipWithError(drawn.error().reason.c_str());
  }
  state.counters["rss_mib"] = ResidentMiB();
  state.SetLabel(renderer->context().description());
}

// Where a frame's time goes, on EGL surfaceless without MSAA. Arg 0: an empty scene (the
// clear, the floor and the read-back); 1: the figures, arrow and highlight without text; 2:
// the whole frame.
void DrawFrameParts(benchmark::State& state) {
  const BenchTick& tick = Tick();
  Scene scene = tick.scene;
  if (state.range(0) < 2) scene.texts.clear();
  if (state.range(0) < 1) {
    scene.figures.clear();
    scene.arrows.clear();
    scene.highlights.clear();
  }
  auto renderer = Renderer::TryCreate(Options(GlBackend::kEglSurfaceless, 0));
  if (!renderer.ok()) {
    state.SkipWithError(renderer.error().reason.c_str());
    return;
  }
  Image image;
  if (!renderer->Draw(scene, &image).ok()) {
    state.SkipWithError("first frame failed");
    return;
  }
  for (auto _ : state) {
    auto drawn = renderer->Draw(scene, &image);
    benchmark::DoNotOptimize(image.rgba.data());
    if (!drawn.ok()) state.SkipWithError(drawn.error().reason.c_str());
  }
}

// Posing both avatars and building the frame's scene: the CPU work a human frame adds before it
// is drawn (the capsule scene's build in the same run, Arg 0, for the ratio).
void BuildScene(benchmark::State& state) {
  const BenchTick& tick = Tick();
  ExerciseFrame frame = tick.frame;
  if (state.range(0) == 0) {
    frame.therapist_avatar = nullptr;
    frame.patient_avatar = nullptr;
  }
  for (auto _ : state) {
    Scene scene = BuildExerciseScene(frame);
    benchmark::DoNotOptimize(scene.figures.data());
  }
}

// From nothing to the first human frame: both bodies read, the context and the renderer made,
// the avatars posed and the frame drawn.
void StartupToFirstFrame(benchmark::State& state, GlBackend backend) {
  const BenchTick& tick = Tick();
  for (auto _ : state) {
    Avatars avatars;
    auto renderer = Renderer::TryCreate(Options(backend, 0));
    if (!renderer.ok()) {
      state.SkipWithError(renderer.error().reason.c_str());
      return;
    }
    ExerciseFrame frame = tick.frame;
    frame.therapist_avatar = &avatars.therapist;
    frame.patient_avatar = &avatars.patient;
    Image image;
    auto drawn = renderer->Draw(BuildExerciseScene(frame), &image);
    if (!drawn.ok()) state.SkipWithError(drawn.error().reason.c_str());
    benchmark::DoNotOptimize(image.rgba.data());
  }
  state.counters["rss_mib"] = ResidentMiB();
}

// Writing one 1280x720 human frame as PNG (the PNG sink's work per frame). Arg: 0 small (the
// docs' setting), 1 fast (the sink's).
void WritePngFrame(benchmark::State& state) {
  const BenchTick& tick = Tick();
  auto renderer = Renderer::TryCreate(Options(GlBackend::kEglSurfaceless, 0));
  Image image;
  if (!renderer.ok() || !renderer->Draw(tick.human_scene, &image).ok()) {
    state.SkipWithError("no frame to write");
    return;
  }
  const std::string path = "/tmp/vt_bench_frame_" + std::to_string(getpid()) + ".png";
  const auto compression = state.range(0) == 1 ? PngCompression::kFast : PngCompression::kSmall;
  for (auto _ : state) {
    if (!WritePng(image, path, compression).ok()) state.SkipWithError("write failed");
  }
  std::ifstream file(path, std::ios::binary | std::ios::ate);
  state.counters["kib"] = static_cast<double>(file.tellg()) / 1024.0;
  std::remove(path.c_str());
}

// Args: MSAA samples (0: none, the daemon's default on llvmpipe; 4: the docs' pictures), figures
// (0 capsules, 1 human).
BENCHMARK_CAPTURE(DrawFrame, egl_surfaceless, GlBackend::kEglSurfaceless)
    ->Args({0, 0})
    ->Args({0, 1})
    ->Args({4, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(DrawFrame, egl_device, GlBackend::kEglDevice)
    ->Args({0, 0})
    ->Args({0, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(DrawFrame, osmesa, GlBackend::kOsMesa)
    ->Args({0, 0})
    ->Args({0, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BuildScene)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);
BENCHMARK(WritePngFrame)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(DrawFrameParts)->DenseRange(0, 2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(StartupToFirstFrame, egl_surfaceless, GlBackend::kEglSurfaceless)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(3);
BENCHMARK_CAPTURE(StartupToFirstFrame, osmesa, GlBackend::kOsMesa)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(3);

}  // namespace
}  // namespace vt::render
