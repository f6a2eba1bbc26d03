// `vtherapist record`: a demonstration captured from a body source, written as a skeleton
// stream or made into an exercise library entry.
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>

#include "daemon/cli/command.h"
#include "daemon/cli/demonstration_commands.h"
#include "daemon/cli/shipped_config_dir.h"
#include "daemon/core/clock.h"
#include "daemon/core/stream_capture.h"
#include "hal/openni_body_source.h"
#include "hal/replay_body_source.h"
#include "motion/skeleton_stream_csv.h"
#include "vision/part_forest.h"

namespace vt::cli {
namespace {

constexpr int kExitUnavailable = 69;  // EX_UNAVAILABLE: the sensor cannot be used
// Polled faster than any source delivers, so every frame is seen once.
constexpr double kPollPeriodS = 1.0 / 120;
// A sensor gone for this long ends the capture (what was captured is kept).
constexpr double kGiveUpAfterS = 3.0;

struct RecordArgs {
  std::string sensor;
  std::string replay;
  double seconds = 20;
  double countdown_s = 3;
  std::string output;
  daemon::DemonstrationOptions options;
  bool sensor_given = false;
  // The tracker's body-part model; the shipped one unless given ("" fits the body model alone).
  std::string model = ShippedConfigDir() + "/models/body-parts.forest";
};

bool IsRecording(const std::string& path) {
  return path.size() > 4 && path.compare(path.size() - 4, 4, ".oni") == 0;
}

// Captures until `seconds` of frames, the end of a recording, or a sensor gone for good.
daemon::StreamCapture Capture(hal::BodySource& source, daemon::Clock& clock, double seconds,
                              const std::string& description) {
  daemon::StreamCapture capture(source.joint_names(), description);
  hal::BodyFrame frame;
  const double start = clock.Now();
  double next = start;
  double lost_since = -1;
  for (;;) {
    const double now = clock.Now();
    const hal::SourceStatus status = source.Poll(now, &frame);
    if (status == hal::SourceStatus::kNewFrame) capture.Add(frame);
    if (status == hal::SourceStatus::kEnded) break;
    if (status == hal::SourceStatus::kDisconnected) {
      if (lost_since < 0) lost_since = now;
      if (now - lost_since > kGiveUpAfterS) {
        std::cerr << "vtherapist: record: " << source.Describe() << ": gone; keeping "
                  << capture.frames() << " frames\n";
        break;
      }
    } else {
      lost_since = -1;
    }
    // Frame time counts, so a recording played faster than real time still gives `seconds`;
    // the clock guards a source that delivers nothing.
    if (capture.duration_s() >= seconds || now - start > seconds + kGiveUpAfterS) break;
    next += kPollPeriodS;
    clock.SleepUntil(next);
  }
  if (capture.dropped() > 0) {
    std::cerr << "vtherapist: record: " << capture.dropped()
              << " frames dropped (out of order or of the wrong size)\n";
  }
  return capture;
}

int SaveToLibrary(const daemon::StreamCapture& capture, daemon::DemonstrationOptions options,
                  const std::string& description) {
  bool could_not_write = false;
  auto motion = daemon::FitCapturedStream(capture, "vtherapist", &could_not_write);
  if (!motion && could_not_write) return Fail(kExitCantCreat, motion.error().Message());
  if (!motion) return Fail(kExitDataErr, description + ": " + motion.error().reason);
  if (options.source.empty()) options.source = "recorded from " + description;
  auto saved = daemon::SaveDemonstration(*motion, options);
  if (!saved) return Fail(kExitDataErr, description + ": " + saved.error().Message());
  std::cout << DemonstrationSummary(*saved).dump(2) << "\n";
  return kExitOk;
}

int RunRecord(const RecordArgs& args) {
  if (args.sensor_given == !args.replay.empty()) {
    return Fail(kExitUsage, "record: give exactly one of --sensor URI and --replay FILE.csv");
  }
  if (args.output.empty() == args.options.name.empty()) {
    return Fail(kExitUsage, "record: give exactly one of -o OUT.csv and --name NAME");
  }
  if (!args.options.name.empty() && args.options.library.empty()) {
    return Fail(kExitUsage, "record: --name needs --library DIR");
  }
  if (!(args.seconds > 0 && args.seconds <= 600) ||
      !(args.countdown_s >= 0 && args.countdown_s <= 60)) {
    return Fail(kExitUsage, "record: --seconds must be in (0, 600] and --countdown in [0, 60]");
  }

  std::unique_ptr<hal::BodySource> source;
  std::unique_ptr<daemon::Clock> clock;
  std::string description;
  if (!args.replay.empty()) {
    auto replay = hal::ReplayBodySource::Open(args.replay);
    if (!replay) return Fail(kExitDataErr, replay.error().Message());
    source = std::move(*replay);
    // A replay needs no waiting: it runs on simulated time, as fast as it can.
    clock = std::make_unique<daemon::VirtualClock>();
    description = "replay of " + args.replay;
  } else {
    std::error_code ec;
    if (IsRecording(args.sensor) && !std::filesystem::is_regular_file(args.sensor, ec)) {
      return Fail(kExitNoInput, args.sensor + ": no such file");
    }
    hal::OpenNiBodySourceOptions options;
    if (!args.model.empty()) {
      auto model = vision::PartForest::Load(args.model);
      if (!model) return Fail(kExitDataErr, model.error().Message());
      options.tracker.parts = std::make_shared<const vision::PartForest>(std::move(model).value());
    }
    source = std::make_unique<hal::OpenNiBodySource>(args.sensor, options);
    if (IsRecording(args.sensor)) {
      clock = std::make_unique<daemon::VirtualClock>();
    } else {
      clock = std::make_unique<daemon::MonotonicClock>();
    }
    description = "sensor " + (args.sensor.empty() ? std::string("(first found)") : args.sensor);
  }

  if (clock->kind() == daemon::ClockKind::kMonotonic) {
    for (int s = static_cast<int>(std::ceil(args.countdown_s)); s > 0; --s) {
      std::cerr << "vtherapist: record: starting in " << s << " s\n";
      clock->SleepUntil(clock->Now() + 1.0);
    }
  }
  std::cerr << "vtherapist: record: capturing " << args.seconds << " s from " << description
            << "\n";
  const daemon::StreamCapture capture = Capture(*source, *clock, args.seconds, description);
  if (capture.frames() < 2) {
    return Fail(kExitUnavailable,
                description + ": no body was captured (" + source->Describe() + ")");
  }
  if (!args.output.empty()) {
    if (auto written = motion::WriteSkeletonStreamCsvFile(args.output, capture.stream());
        !written) {
      return Fail(kExitCantCreat, written.error().Message());
    }
    std::cout << nlohmann::json{{"output", args.output},
                                {"frames", capture.frames()},
                                {"duration_s", capture.duration_s()},
                                {"dropped", capture.dropped()},
                                {"source", description}}
                     .dump(2)
              << "\n";
    return kExitOk;
  }
  return SaveToLibrary(capture, args.options, description);
}

}  // namespace

void AddRecordCommand(CLI::App& app, int* exit_status) {
  auto args = std::make_shared<RecordArgs>();
  CLI::App* cmd = app.add_subcommand(
      "record", "Capture a demonstration from a depth sensor (or a replayed recording)");
  cmd->add_option("--sensor", args->sensor,
                  "OpenNI2 device URI, \"\" for the first found, or an .oni recording")
      ->each([args](const std::string&) { args->sensor_given = true; });
  cmd->add_option("--replay", args->replay, "a skeleton-stream CSV replayed as the body source");
  cmd->add_option("--model", args->model,
                  "the tracker's body-part model (default: the shipped "
                  "config/models/body-parts.forest; \"\" for the body-model fit alone)");
  cmd->add_option("--seconds", args->seconds, "how long to capture (default 20)");
  cmd->add_option("--countdown", args->countdown_s,
                  "seconds before a live capture starts (default 3)");
  cmd->add_option("-o", args->output, "write the captured skeleton stream to this .csv");
  cmd->add_option("--name", args->options.name, "make a library entry of this folder name");
  cmd->add_option("--library", args->options.library, "the exercise library folder");
  cmd->add_option("--title", args->options.title, "what the patient is shown");
  cmd->add_flag("--replace", args->options.replace, "replace an entry of the same name");
  cmd->callback([args, exit_status] { *exit_status = RunRecord(*args); });
}

}  // namespace vt::cli
