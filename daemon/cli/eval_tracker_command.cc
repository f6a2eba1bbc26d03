// `vtherapist eval-tracker --manifest FILE [--json]`: synthesises every recording of a manifest
// (vision/depth_manifest.h) through the depth world, tracks it with today's tracker and reports
// its errors against the ground truth per split and scene (vision/tracker_evaluation.h). With
// --event, each recording is tracked a second time with a recovery event drawn into it
// (vision/recovery_event.h), and how soon the tracker came back is reported too
// (vision/tracker_recovery.h).
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include "daemon/cli/command.h"
#include "daemon/cli/depth_commands.h"
#include "daemon/cli/depth_world_input.h"
#include "daemon/cli/shipped_config_dir.h"
#include "vision/body_name.h"
#include "vision/depth_manifest.h"
#include "vision/depth_synthesis.h"
#include "vision/depth_tracker.h"
#include "vision/depth_world.h"
#include "vision/part_forest.h"
#include "vision/recovery_event.h"
#include "vision/tracker_evaluation.h"
#include "vision/tracker_recovery.h"

namespace vt::cli {
namespace {

struct EvalTrackerArgs {
  std::string manifest;
  std::string data;
  std::string bodies;
  std::string split;
  bool json = false;
  int jobs = 1;
  int max_frames = 0;
  std::string model;
  bool baseline = false;
  bool per_recording = false;
  std::string event_name;
  std::optional<vision::RecoveryEvent> event;
};

// The trackers evaluated side by side on the same frames: the one asked for (with the part
// model when given) and, with --baseline, today's tracker without it.
using TrackerSetups = std::vector<vision::DepthTrackerOptions>;

// One row's outcome, per tracker.
struct RowResult {
  std::vector<vision::TrackerErrorAccumulator> errors;
  // With --event: per tracker, how soon it came back (empty when the recording is too short).
  std::vector<std::optional<vision::RecoveryResult>> recovery;
  std::string error;  // Non-empty when the row could not be evaluated.
};

// One frame as the trackers see it: as rendered, and with the event drawn into it (when the
// frame lies in the event's window).
struct RowFrame {
  vision::DepthImage image;
  std::optional<vision::DepthImage> disturbed;
};

// Each tracker over `count` frames (rendered one at a time by `next`), as skeleton streams with
// the tracker's joints; `ms` gets each tracker's time per frame. With `disturbed`, a second copy
// of every tracker sees the frames with the event; its streams follow the first ones'.
template <typename NextFrame>
std::vector<motion::SkeletonStream> TrackFrames(int count, NextFrame next,
                                                const TrackerSetups& setups, bool disturbed,
                                                std::vector<double>* ms) {
  std::vector<vision::DepthTracker> trackers(setups.begin(), setups.end());
  if (disturbed) {
    for (const auto& setup : setups) trackers.emplace_back(setup);
  }
  std::vector<motion::SkeletonStream> out(trackers.size());
  for (auto& stream : out) stream.joint_names = vision::DepthTracker::JointNames();
  std::vector<double> total_ms(setups.size(), 0.0);
  for (int f = 0; f < count; ++f) {
    const RowFrame frame = next(f);
    for (size_t t = 0; t < setups.size(); ++t) {
      const auto start = std::chrono::steady_clock::now();
      const vision::DepthTrackedBody body = trackers[t].Track(frame.image);
      total_ms[t] +=
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
              .count();
      vision::AppendTrackedFrame(body, f / 30.0, &out[t]);
    }
    for (size_t t = setups.size(); t < trackers.size(); ++t) {
      const vision::DepthTrackedBody body =
          trackers[t].Track(frame.disturbed ? *frame.disturbed : frame.image);
      vision::AppendTrackedFrame(body, f / 30.0, &out[t]);
    }
  }
  ms->assign(setups.size(), 0.0);
  for (size_t t = 0; t < setups.size(); ++t) (*ms)[t] = count > 0 ? total_ms[t] / count : 0.0;
  return out;
}

RowResult EvaluateRow(const vision::DepthManifestRow& row, const EvalTrackerArgs& args,
                      const TrackerSetups& setups, const std::string& manifest_name) {
  RowResult result;
  const std::filesystem::path path = ManifestRecordingPath(row, args.data);
  const vision::DepthIntrinsics intrinsics;
  motion::SkeletonStream truth;
  std::vector<motion::SkeletonStream> tracked;
  std::vector<double> ms;
  vision::RecoveryWindow window;
  if (row.sensor == vision::DepthSensor::kCapsuleLegacy) {
    int status = 0;
    // LoadMotionStream prints its reason; the row's failure goes into the report too.
    const std::optional<motion::SkeletonStream> stream = LoadMotionStream(path.string(), &status);
    if (!stream) {
      result.error =
          manifest_name + ":" + std::to_string(row.line) + ": cannot read " + path.string();
      return result;
    }
    vision::DepthSynthesisOptions options;
    options.intrinsics = intrinsics;
    options.seed = row.seed;
    truth = vision::PlaceBeforeSensor(*stream);
    const auto frames = vision::SynthesizeDepth(truth, options);
    const int count = args.max_frames > 0
                          ? std::min(args.max_frames, static_cast<int>(frames.size()))
                          : static_cast<int>(frames.size());
    // The capsule world has no labels to draw an event with: no recovery counted for it.
    tracked = TrackFrames(
        count,
        [&](int f) {
          return RowFrame{frames[static_cast<size_t>(f)], std::nullopt};
        },
        setups, false, &ms);
    truth.times.resize(static_cast<size_t>(count));
    truth.positions.resize(static_cast<size_t>(count) * truth.joint_count());
    truth.tracked.resize(static_cast<size_t>(count) * truth.joint_count());
  } else {
    auto world = ManifestRowWorld(row, args.data, args.bodies, manifest_name, intrinsics);
    if (!world) {
      result.error = world.error().Message();
      return result;
    }
    const int count = args.max_frames > 0 ? std::min(args.max_frames, (*world)->frame_count())
                                          : (*world)->frame_count();
    truth = vision::EmptyKinectStream();
    window = args.event ? vision::RecoveryWindowFor(count, (*world)->fps()) : window;
    tracked = TrackFrames(
        count,
        [&](int f) {
          vision::KinectFrame joints;
          RowFrame frame{(*world)->Render(f, &joints), std::nullopt};
          vision::AppendKinectFrame(joints, f / (*world)->fps(), &truth);
          if (window.Contains(f)) {
            frame.disturbed = frame.image;
            if (*args.event == vision::RecoveryEvent::kLeave) {
              vision::RemovePerson((*world)->last_ideal(), &*frame.disturbed);
            } else {
              vision::OccludeRightArm(joints, &*frame.disturbed);
            }
          }
          return frame;
        },
        setups, args.event.has_value(), &ms);
  }
  result.errors.resize(setups.size());
  for (size_t t = 0; t < setups.size(); ++t) {
    if (Status added = result.errors[t].Add(path.string(), truth, tracked[t], ms[t]); !added.ok()) {
      result.error =
          manifest_name + ":" + std::to_string(row.line) + ": " + added.error().Message();
    }
  }
  if (args.event) result.recovery.resize(setups.size());
  if (args.event && window.first < window.end) {
    for (size_t t = 0; t < setups.size(); ++t) {
      auto recovery =
          vision::MeasureRecovery(truth, tracked[setups.size() + t], tracked[t], window);
      if (!recovery) {
        result.error =
            manifest_name + ":" + std::to_string(row.line) + ": " + recovery.error().Message();
        continue;
      }
      result.recovery[t] = *recovery;
    }
  }
  return result;
}

// The group of all a split's scenes (no scene is called so).
constexpr const char* kAllScenes = "all";

nlohmann::json StatisticsJson(const vision::ErrorStatistics& s, double scale) {
  nlohmann::json out = {{"samples", s.samples}};
  out["mean"] = s.mean ? nlohmann::json(*s.mean * scale) : nlohmann::json(nullptr);
  out["median"] = s.median ? nlohmann::json(*s.median * scale) : nlohmann::json(nullptr);
  return out;
}

nlohmann::json OptionalJson(const std::optional<double>& value) {
  return value ? nlohmann::json(*value) : nlohmann::json(nullptr);
}

nlohmann::json SummaryJson(const vision::TrackerErrorSummary& s) {
  nlohmann::json joints = nlohmann::json::object();
  for (const auto& joint : s.joints) joints[joint.joint] = StatisticsJson(joint.error_m, 1.0);
  return {{"recordings", s.recordings},
          {"frames", s.frames},
          {"joints_m", joints},
          {"arm_m", StatisticsJson(s.arm_error_m, 1.0)},
          {"shoulder_elevation_deg", StatisticsJson(s.elevation_both_deg, 1.0)},
          {"joint_off_share", OptionalJson(s.joint_off_share)},
          {"lost_share", OptionalJson(s.lost_share)},
          {"ms_per_frame", OptionalJson(s.ms_per_frame)}};
}

std::string Cm(const std::optional<double>& metres) {
  if (!metres) return "   -";
  char text[32];
  std::snprintf(text, sizeof text, "%5.1f", *metres * 100.0);
  return text;
}

std::string Percent(const std::optional<double>& share) {
  if (!share) return "   -";
  char text[32];
  std::snprintf(text, sizeof text, "%4.0f%%", *share * 100.0);
  return text;
}

// Per split: overall ("all"), per scene and per sensor model, in row order (the medians do not
// depend on it). A sensor's group is named kSensorGroup + its name (no scene is called so).
using SplitGroups = std::map<std::string, std::map<std::string, vision::TrackerErrorAccumulator>>;
constexpr std::string_view kSensorGroup = "sensor ";

bool IsSensorGroup(const std::string& group) { return group.starts_with(kSensorGroup); }

SplitGroups GroupRows(const std::vector<const vision::DepthManifestRow*>& rows,
                      const std::vector<RowResult>& results, size_t tracker) {
  SplitGroups groups;
  for (size_t i = 0; i < rows.size(); ++i) {
    if (!results[i].error.empty()) continue;
    const std::string split(vision::DepthSplitName(rows[i]->split));
    groups[split][vision::SceneKindName(rows[i]->scene)].Merge(results[i].errors[tracker]);
    groups[split][std::string(kSensorGroup) + std::string(vision::DepthSensorName(rows[i]->sensor))]
        .Merge(results[i].errors[tracker]);
    groups[split][kAllScenes].Merge(results[i].errors[tracker]);
  }
  return groups;
}

nlohmann::json SplitsJson(const SplitGroups& groups) {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& [split, scenes] : groups) {
    nlohmann::json by_scene = nlohmann::json::object(), by_sensor = nlohmann::json::object();
    for (const auto& [group, errors] : scenes) {
      if (IsSensorGroup(group)) {
        by_sensor[group.substr(kSensorGroup.size())] = SummaryJson(errors.Summary());
      } else if (group != kAllScenes) {
        by_scene[group] = SummaryJson(errors.Summary());
      }
    }
    out[split] = {{"overall", SummaryJson(scenes.at(kAllScenes).Summary())},
                  {"scenes", by_scene},
                  {"sensors", by_sensor}};
  }
  return out;
}

void PrintTable(const SplitGroups& groups) {
  std::printf("%-10s %-11s %5s %6s %8s %8s %8s %7s %6s %6s\n", "split", "scene", "recs", "frames",
              "arm cm", "wrist cm", "elev deg", "off", "lost", "ms");
  for (const auto& [split, scenes] : groups) {
    auto line = [&](const std::string& scene, const vision::TrackerErrorSummary& s) {
      const auto& wrist = s.joints[2].error_m.mean;
      char elevation[32] = "   -";
      if (s.elevation_both_deg.mean) {
        std::snprintf(elevation, sizeof elevation, "%5.1f", *s.elevation_both_deg.mean);
      }
      std::printf("%-10s %-11s %5lld %6lld %8s %8s %8s %7s %6s %6.1f\n", split.c_str(),
                  scene.c_str(), static_cast<long long>(s.recordings),
                  static_cast<long long>(s.frames), Cm(s.arm_error_m.mean).c_str(),
                  Cm(wrist).c_str(), elevation, Percent(s.joint_off_share).c_str(),
                  Percent(s.lost_share).c_str(), s.ms_per_frame.value_or(0.0));
    };
    for (const auto& [group, errors] : scenes) {
      if (group != kAllScenes && !IsSensorGroup(group)) line(group, errors.Summary());
    }
    for (const auto& [group, errors] : scenes) {
      if (IsSensorGroup(group))
        line("[" + group.substr(kSensorGroup.size()) + "]", errors.Summary());
    }
    line(kAllScenes, scenes.at(kAllScenes).Summary());
  }
}

// Each row on its own (--per-recording): a scene's mean weighs its recordings by their frames, so
// one long recording, or one subject's way of holding the other arm, can make most of it.
nlohmann::json RecordingsJson(const std::vector<const vision::DepthManifestRow*>& rows,
                              const std::vector<RowResult>& results, size_t tracker) {
  nlohmann::json out = nlohmann::json::array();
  for (size_t i = 0; i < rows.size(); ++i) {
    if (!results[i].error.empty()) continue;
    const vision::DepthManifestRow& row = *rows[i];
    nlohmann::json entry = SummaryJson(results[i].errors[tracker].Summary());
    entry.erase("recordings");
    entry["line"] = row.line;
    entry["recording"] = row.recording;
    entry["body"] = vision::FormatBodyName(row.body);
    entry["scene"] = vision::SceneKindName(row.scene);
    entry["sensor"] = vision::DepthSensorName(row.sensor);
    entry["split"] = vision::DepthSplitName(row.split);
    out.push_back(std::move(entry));
  }
  return out;
}

void PrintRecordings(const std::vector<const vision::DepthManifestRow*>& rows,
                     const std::vector<RowResult>& results, size_t tracker) {
  std::printf("%5s %-10s %-10s %-7s %-50s %-44s %6s %8s %8s %7s %6s\n", "line", "split", "scene",
              "sensor", "recording", "body", "frames", "arm cm", "wrist cm", "off", "lost");
  for (size_t i = 0; i < rows.size(); ++i) {
    if (!results[i].error.empty()) continue;
    const vision::DepthManifestRow& row = *rows[i];
    const vision::TrackerErrorSummary s = results[i].errors[tracker].Summary();
    std::printf("%5d %-10s %-10s %-7s %-50s %-44s %6lld %8s %8s %7s %6s\n", row.line,
                std::string(vision::DepthSplitName(row.split)).c_str(),
                std::string(vision::SceneKindName(row.scene)).c_str(),
                std::string(vision::DepthSensorName(row.sensor)).c_str(), row.recording.c_str(),
                vision::FormatBodyName(row.body).c_str(), static_cast<long long>(s.frames),
                Cm(s.arm_error_m.mean).c_str(), Cm(s.joints[2].error_m.mean).c_str(),
                Percent(s.joint_off_share).c_str(), Percent(s.lost_share).c_str());
  }
}

// How many recordings the tracker came back on, of a group (--event).
struct RecoveryCounts {
  int64_t recordings = 0;
  int64_t settled = 0;                // within 5 cm of the truth on the frame before the event
  int64_t back_to_truth = 0;          // within 5 cm of the truth within 3 frames after it
  int64_t settled_back_to_truth = 0;  // of the settled ones
  int64_t back_to_undisturbed = 0;    // within 5 cm of its own run without the event

  void Add(const vision::RecoveryResult& r) {
    ++recordings;
    settled += r.settled_before ? 1 : 0;
    back_to_truth += r.RecoveredFromTruth() ? 1 : 0;
    settled_back_to_truth += r.settled_before && r.RecoveredFromTruth() ? 1 : 0;
    back_to_undisturbed += r.RecoveredToUndisturbed() ? 1 : 0;
  }
  nlohmann::json Json() const {
    return {{"recordings", recordings},
            {"settled_before", settled},
            {"back_to_truth_within_3_frames", back_to_truth},
            {"settled_and_back_to_truth_within_3_frames", settled_back_to_truth},
            {"back_to_undisturbed_within_3_frames", back_to_undisturbed}};
  }
};

using RecoveryGroups = std::map<std::string, std::map<std::string, RecoveryCounts>>;

RecoveryGroups GroupRecovery(const std::vector<const vision::DepthManifestRow*>& rows,
                             const std::vector<RowResult>& results, size_t tracker) {
  RecoveryGroups groups;
  for (size_t i = 0; i < rows.size(); ++i) {
    if (!results[i].error.empty() || !results[i].recovery[tracker]) continue;
    const std::string split(vision::DepthSplitName(rows[i]->split));
    groups[split][vision::SceneKindName(rows[i]->scene)].Add(*results[i].recovery[tracker]);
    groups[split][kAllScenes].Add(*results[i].recovery[tracker]);
  }
  return groups;
}

nlohmann::json RecoveryJson(const RecoveryGroups& groups) {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& [split, scenes] : groups) {
    for (const auto& [scene, counts] : scenes) out[split][scene] = counts.Json();
  }
  return out;
}

void PrintRecovery(vision::RecoveryEvent event, const RecoveryGroups& groups) {
  std::printf("recovery after \"%s\" (1 s), recordings within 5 cm within 3 frames:\n",
              std::string(vision::RecoveryEventName(event)).c_str());
  std::printf("%-10s %-11s %5s %8s %9s %13s %12s\n", "split", "scene", "recs", "settled",
              "to truth", "settled, back", "to own run");
  for (const auto& [split, scenes] : groups) {
    for (const auto& [scene, c] : scenes) {
      std::printf("%-10s %-11s %5lld %8lld %9lld %13lld %12lld\n", split.c_str(), scene.c_str(),
                  static_cast<long long>(c.recordings), static_cast<long long>(c.settled),
                  static_cast<long long>(c.back_to_truth),
                  static_cast<long long>(c.settled_back_to_truth),
                  static_cast<long long>(c.back_to_undisturbed));
    }
  }
}

int RunEvalTracker(EvalTrackerArgs args) {
  auto manifest = vision::ReadDepthManifest(args.manifest);
  if (!manifest) {
    const bool missing = manifest.error().line == 0;
    return Fail(missing ? kExitNoInput : kExitDataErr, manifest.error().Message());
  }
  std::optional<vision::DepthSplit> only;
  if (!args.split.empty()) {
    only = vision::DepthSplitFromName(args.split);
    if (!only) return Fail(kExitUsage, "--split must be train or validation, got " + args.split);
  }
  if (args.jobs < 1) return Fail(kExitUsage, "--jobs must be at least 1");
  if (!args.event_name.empty()) {
    args.event = vision::RecoveryEventFromName(args.event_name);
    if (!args.event) {
      return Fail(kExitUsage, "--event must be leave or occlude, got " + args.event_name);
    }
  }
  if (args.data.empty()) args.data = SharedDataDir();
  args.bodies = BodiesDir(args.bodies);

  std::vector<const vision::DepthManifestRow*> rows;
  for (const auto& row : manifest->rows) {
    if (!only || row.split == *only) rows.push_back(&row);
  }
  TrackerSetups setups(1);
  if (!args.model.empty()) {
    auto model = vision::PartForest::Load(args.model);
    if (!model) return Fail(kExitDataErr, model.error().Message());
    setups[0].parts = std::make_shared<const vision::PartForest>(std::move(model).value());
  }
  if (args.baseline) setups.emplace_back();
  std::vector<RowResult> results(rows.size());
  std::atomic<size_t> next{0};
  auto worker = [&] {
    for (size_t i = next++; i < rows.size(); i = next++) {
      results[i] = EvaluateRow(*rows[i], args, setups, manifest->name);
    }
  };
  std::vector<std::thread> threads;
  for (int j = 1; j < args.jobs; ++j) threads.emplace_back(worker);
  worker();
  for (auto& thread : threads) thread.join();

  int failed = 0;
  for (const RowResult& result : results) {
    if (result.error.empty()) continue;
    std::cerr << "vtherapist: " << result.error << "\n";
    ++failed;
  }
  nlohmann::json out = {{"manifest", args.manifest}, {"failed_rows", failed}};
  for (size_t t = 0; t < setups.size(); ++t) {
    const bool baseline = t > 0;
    const SplitGroups groups = GroupRows(rows, results, t);
    nlohmann::json& tracker_json = baseline ? out["baseline"] : out;
    if (args.json) {
      tracker_json["splits"] = SplitsJson(groups);
      if (args.per_recording) tracker_json["recordings"] = RecordingsJson(rows, results, t);
      if (args.event) {
        tracker_json["recovery"] = {{"event", vision::RecoveryEventName(*args.event)},
                                    {"splits", RecoveryJson(GroupRecovery(rows, results, t))}};
      }
    } else {
      if (setups.size() > 1) {
        std::printf("%s\n", baseline ? "today's tracker (no part model):"
                                     : ("with the part model " + args.model + ":").c_str());
      }
      PrintTable(groups);
      if (args.per_recording) PrintRecordings(rows, results, t);
      if (args.event) PrintRecovery(*args.event, GroupRecovery(rows, results, t));
    }
  }
  if (args.json) std::cout << out.dump(2) << "\n";
  return failed > 0 ? kExitDataErr : kExitOk;
}

}  // namespace

void AddEvalTrackerCommand(CLI::App& app, int* exit_status) {
  auto args = std::make_shared<EvalTrackerArgs>();
  CLI::App* cmd = app.add_subcommand(
      "eval-tracker",
      "Synthesise every recording of a depth manifest, track it, and report the tracker's "
      "errors against the ground truth per split and scene");
  cmd->add_option("--manifest", args->manifest, "manifest CSV (eval/depth-dev-set.csv)")
      ->required();
  cmd->add_flag("--json", args->json, "print JSON");
  cmd->add_option("--jobs", args->jobs, "recordings evaluated at once (1)");
  cmd->add_option("--split", args->split, "only train or validation rows");
  cmd->add_option("--max-frames", args->max_frames, "at most this many frames per recording");
  cmd->add_option("--model", args->model, "the tracker's body-part model (vtherapist train-parts)");
  cmd->add_flag("--baseline", args->baseline,
                "also evaluate the tracker without a part model on the same frames");
  cmd->add_flag("--per-recording", args->per_recording,
                "also report each manifest row on its own (its line, recording, body, scene, "
                "sensor)");
  cmd->add_option("--event", args->event_name,
                  "also track each recording with a 1 s event drawn in and report how soon the "
                  "tracker comes back: leave (the person leaves the view) or occlude (a board "
                  "hides the right arm)");
  cmd->add_option("--data", args->data, "folder relative recordings are read from (shared/data)");
  cmd->add_option("--bodies", args->bodies,
                  "folder of *_hires.glb bodies ($VT_BODIES_DIR, else shared/assets/human)");
  cmd->callback([args, exit_status] { *exit_status = RunEvalTracker(*args); });
}

}  // namespace vt::cli
