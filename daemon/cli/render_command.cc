// `vtherapist render`: one 1280x720 frame (--time T --png OUT) or the whole repetition as a
// numbered PNG sequence (--frames DIR) of the therapist playing a parameterized exercise.
#include "daemon/cli/render_command.h"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "daemon/cli/command.h"
#include "daemon/cli/exercise_input.h"
#include "daemon/cli/shipped_config_dir.h"
#include "motion/forward_kinematics.h"
#include "motion/parameterized_player.h"
#include "render/avatar.h"
#include "render/exercise_scene.h"
#include "render/png_sink.h"
#include "render/renderer.h"
#include "vision/body_name.h"

namespace vt::cli {
namespace {

constexpr int kExitUnavailable = 69;  // EX_UNAVAILABLE: no GL context could be made
// Frame rate of a --frames sequence when --fps is not given (the kiosk's rate).
constexpr double kDefaultSequenceFps = 30.0;

struct RenderArgs {
  std::string input;
  motion::Prescription prescription;
  std::optional<double> time_s;
  std::string png;
  std::string frames_dir;
  double fps = kDefaultSequenceFps;
  std::string backend = "auto";
  int samples = 4;
  std::string figure = std::string(render::FigureStyleName(render::FigureStyle::kHuman));
  std::string body = std::string(render::kDefaultTherapistBody);
};

// What the patient reads for each playback phase.
std::string PhaseCaption(motion::PlaybackPhase phase) {
  switch (phase) {
    case motion::PlaybackPhase::kInit:
      return "Moving up";
    case motion::PlaybackPhase::kHold:
      return "Hold";
    case motion::PlaybackPhase::kReturn:
      return "Moving down";
    case motion::PlaybackPhase::kWait:
      return "Rest";
    case motion::PlaybackPhase::kDone:
      return "Done";
  }
  return {};
}

// Plays `input`: parameterized when the analysis allows it, else the clip as recorded.
class Playback {
 public:
  Playback(const ExerciseInput& input, std::optional<motion::ParameterizedPlayer> player)
      : input_(input), player_(std::move(player)) {
    local_.Resize(skeleton().joint_count());
  }
  const motion::Skeleton& skeleton() const { return input_.file.document.skeleton; }
  double duration() const {
    return player_ ? player_->duration() : input_.constant_rate.duration();
  }
  // The model pose at `time_s` into `pose`; the phase name into `phase` ("" when unknown).
  void PoseAt(double time_s, motion::ModelPose* pose, std::string* phase) {
    if (player_) {
      player_->Sample(time_s, &local_);
      *phase = PhaseCaption(player_->StateAt(time_s).phase);
    } else {
      input_.constant_rate.Sample(time_s, &local_);
      phase->clear();
    }
    motion::LocalToModel(skeleton(), local_, pose);
  }

 private:
  const ExerciseInput& input_;
  std::optional<motion::ParameterizedPlayer> player_;
  motion::LocalPose local_;
};

int RunRender(const RenderArgs& args) {
  int status = kExitOk;
  if (args.png.empty() == args.frames_dir.empty()) {
    return Fail(kExitUsage, "render: give exactly one of --png OUT (with --time) or --frames DIR");
  }
  if (!args.png.empty() && !args.time_s.has_value()) {
    return Fail(kExitUsage, "render: --png needs --time T (seconds)");
  }
  if (args.time_s.has_value() && (!std::isfinite(*args.time_s) || *args.time_s < 0.0)) {
    return Fail(kExitUsage, "render: --time must be a finite number of seconds >= 0");
  }
  if (!(args.fps > 0.0 && args.fps <= 240.0)) {
    return Fail(kExitUsage, "render: --fps must be in (0, 240]");
  }
  if (auto valid = motion::ValidatePrescription(args.prescription); !valid.ok()) {
    return Fail(kExitUsage, valid.error().reason);
  }
  auto backend = render::ParseGlBackend(args.backend);
  if (!backend.ok()) return Fail(kExitUsage, "render: --backend: " + backend.error().reason);
  if (auto body = vision::ParseBodyName(args.body); !body || body->is_blend()) {
    return Fail(kExitUsage, "render: --body: " +
                                (body ? "\"" + args.body + "\" is a blend" : body.error().reason));
  }
  if (!args.frames_dir.empty() && !std::filesystem::is_directory(args.frames_dir)) {
    return Fail(kExitCantCreat, args.frames_dir + ": not a folder (create it first)");
  }

  auto input = LoadExercise(args.input, &status);
  if (!input) return status;
  auto analysis = AnalyzeOrFail(*input, input->constant_rate, args.input, &status);
  if (!analysis) return status;
  std::optional<motion::ParameterizedPlayer> player;
  if (analysis->parameterizable) {
    auto prepared = motion::ParameterizedPlayer::Prepare(
        input->file.document.skeleton, input->constant_rate, *analysis, args.prescription);
    if (!prepared.ok()) return Fail(kExitDataErr, args.input + ": " + prepared.error().reason);
    player = std::move(prepared.value());
  }
  Playback playback(*input, std::move(player));

  // The therapist's body from the shipped bodies; a bad one is a device that cannot be used.
  std::optional<render::Avatar> avatar;
  if (args.figure == render::FigureStyleName(render::FigureStyle::kHuman)) {
    auto loaded = render::Avatar::LoadNamed(ShippedConfigDir() + "/bodies", args.body,
                                            render::TherapistLook(render::SkinTone::kMediumLight));
    if (!loaded) return Fail(kExitUnavailable, "render: --body: " + loaded.error().Message());
    avatar.emplace(std::move(*loaded));
  }

  const auto start = std::chrono::steady_clock::now();
  render::RendererOptions options;
  options.context.backend = *backend;
  options.samples = args.samples;
  auto renderer = render::Renderer::TryCreate(options);
  if (!renderer.ok()) return Fail(kExitUnavailable, "render: " + renderer.error().reason);

  render::PngSink sink = args.frames_dir.empty() ? render::PngSink::Snapshot(args.png)
                                                 : render::PngSink::Sequence(args.frames_dir);
  const int frame_count =
      args.frames_dir.empty()
          ? 1
          : static_cast<int>(std::floor(playback.duration() * args.fps + 1e-9)) + 1;
  const std::string repetition = "Repetition 1 of " + std::to_string(args.prescription.repetitions);
  motion::ModelPose pose;
  std::string phase;
  render::Image image;
  double draw_ms = 0.0;
  for (int f = 0; f < frame_count; ++f) {
    const double t = args.frames_dir.empty() ? *args.time_s : f / args.fps;
    playback.PoseAt(t, &pose, &phase);
    render::ExerciseFrame frame;
    frame.therapist_skeleton = &playback.skeleton();
    frame.therapist_pose = &pose;
    frame.instruction = "Follow the therapist";
    frame.repetition = repetition;
    frame.score_detail = phase;
    frame.therapist_avatar = avatar ? &*avatar : nullptr;
    const render::Scene scene = render::BuildExerciseScene(
        frame, static_cast<double>(renderer->width()) / renderer->height());
    const auto before = std::chrono::steady_clock::now();
    auto drawn = renderer->Draw(scene, &image);
    draw_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - before)
                   .count();
    if (!drawn.ok()) return Fail(kExitUnavailable, "render: " + drawn.error().reason);
    if (auto shown = sink.Show(image, f); !shown.ok()) {
      return Fail(kExitCantCreat, shown.error().Message());
    }
  }
  const double total_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  nlohmann::json summary = {
      {"output", args.frames_dir.empty() ? args.png : args.frames_dir},
      {"frames", frame_count},
      {"width", renderer->width()},
      {"height", renderer->height()},
      {"backend", std::string(render::GlBackendName(renderer->context().backend()))},
      {"gl", renderer->context().description()},
      {"duration_s", playback.duration()},
      {"parameterized", analysis->parameterizable},
      {"figure", args.figure},
      {"draw_ms_mean", draw_ms / frame_count},
      {"total_ms", total_ms}};
  if (args.time_s.has_value()) summary["time_s"] = *args.time_s;
  if (!args.frames_dir.empty()) summary["fps"] = args.fps;
  std::cout << summary.dump(2) << "\n";
  return kExitOk;
}

}  // namespace

void AddRenderCommand(CLI::App& app, int* exit_status) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* cmd = app.add_subcommand(
      "render", "Render 1280x720 frames of the therapist playing an exercise to PNG");
  cmd->add_option("FILE", args->input, "exercise motion (.bvh or .csv)")->required();
  cmd->add_option("--amplitude", args->prescription.amplitude,
                  "fraction of the demonstrated amplitude, in (0, 1] (default 1)");
  cmd->add_option("--hold", args->prescription.hold_s, "seconds held at the top (default 0)");
  cmd->add_option("--wait", args->prescription.wait_s,
                  "seconds at rest between repetitions (default 0)");
  cmd->add_option("--speed", args->prescription.speed, "speed multiplier (default 1)");
  cmd->add_option("--time", args->time_s, "seconds into the playback of the --png frame");
  cmd->add_option("--png", args->png, "write the one frame at --time to this PNG");
  cmd->add_option("--frames", args->frames_dir,
                  "write the whole repetition as DIR/frame_00000.png, ... (DIR must exist)");
  cmd->add_option("--fps", args->fps, "frame rate of --frames (default 30)");
  cmd->add_option("--backend", args->backend,
                  "GL back end: auto, egl-device, egl-surfaceless or osmesa (default auto)");
  cmd->add_option("--samples", args->samples, "multisample anti-aliasing samples (default 4)");
  cmd->add_option("--figure", args->figure,
                  "the therapist as a human body or as capsules (default human)")
      ->check(CLI::IsMember({"human", "capsules"}));
  cmd->add_option("--body", args->body,
                  "the therapist's body, one of config/bodies (default female_average)");
  cmd->callback([args, exit_status] { *exit_status = RunRender(*args); });
}

}  // namespace vt::cli
