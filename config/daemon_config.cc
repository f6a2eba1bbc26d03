#include "config/daemon_config.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <limits>
#include <optional>
#include <utility>

#include "config/avatar_keys.h"
#include "config/error_log.h"
#include "config/language_code.h"
#include "config/patient_profile_file.h"
#include "config/prescription_reader.h"
#include "config/program_reader.h"
#include "config/toml_reader.h"

namespace vt::config {
namespace {

namespace fs = std::filesystem;

constexpr int64_t kMaxSeed = std::numeric_limits<int64_t>::max();

bool EndsWithOni(const std::string& text) {
  if (text.size() < 4) return false;
  std::string ext = text.substr(text.size() - 4);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".oni";
}

void ReadLoop(TableReader& t, LoopConfig* out) {
  t.Number("rate_hz", Range::Closed(1, 240), &out->rate_hz);
  t.Bool("own_core", &out->own_core);
}

void ReadSession(TableReader& t, SessionConfig* out) {
  t.Number("countdown_s", Range::Closed(0, 60), &out->countdown_s);
  t.Number("rest_s", Range::Closed(0, 600), &out->rest_s);
  t.Number("done_s", Range::Closed(0, 600), &out->done_s);
  t.String("patient_id", &out->patient_id, false, 64);
  t.Bool("auto_start", &out->auto_start);
}

void ReadSimulated(TableReader& t, BodySourceConfig* out) {
  if (t.Path("patient", PathKind::kExistingFile, &out->patient_path)) {
    std::vector<Error> errors;
    Result<motion::PatientProfile> profile = LoadPatientProfile(out->patient_path, &errors);
    if (profile) {
      out->patient = std::move(profile).value();
    } else {
      t.log()->AddAll(errors, t.OrderLine("patient"));
    }
  }
  out->seed = out->patient.seed;
  if (t.Integer("seed", 0, kMaxSeed, &out->seed)) out->patient.seed = out->seed;
}

void ReadBodySource(TableReader& t, BodySourceConfig* out) {
  if (t.Has("kind") && !t.Choice("kind",
                                 {{"simulated", BodySourceKind::kSimulated},
                                  {"replay", BodySourceKind::kReplay},
                                  {"openni", BodySourceKind::kOpenNi}},
                                 &out->kind)) {
    t.SkipAll();  // without a kind, what the other keys mean is unknown
    return;
  }
  t.RejectKeysOfOtherKinds(
      "kind", BodySourceKindName(out->kind),
      {{"simulated", {"patient", "seed"}}, {"replay", {"file", "loop"}}, {"openni", {"uri"}}});
  switch (out->kind) {
    case BodySourceKind::kSimulated:
      ReadSimulated(t, out);
      break;
    case BodySourceKind::kReplay:
      if (t.Require("file")) t.Path("file", PathKind::kExistingFile, &out->file);
      t.Bool("loop", &out->loop);
      break;
    case BodySourceKind::kOpenNi:
      // A recording is a file beside the configuration like any other path; a device URI is
      // passed on as written.
      if (t.String("uri", &out->uri, true) && EndsWithOni(out->uri)) {
        t.Path("uri", PathKind::kExistingFile, &out->uri);
      }
      break;
  }
}

void ReadGpioLine(TableReader& t, std::string_view key, hal::GpioLine* out) {
  if (!t.Require(key)) return;
  const toml::node* node = t.Node(key);
  if (node->is_string()) {
    out->offset = -1;
    t.String(key, &out->name, false, 128);
  } else if (node->is_integer()) {
    out->name.clear();
    t.Integer(key, 0, hal::kMaxGpioLineOffset, &out->offset);
  } else {
    t.FailWrongType(key, *node, "a line name (a string) or offset (an integer)");
  }
}

void ReadButtons(TableReader& t, ButtonsConfig* out) {
  if (t.Has("kind") && !t.Choice("kind",
                                 {{"none", ButtonsKind::kNone},
                                  {"scripted", ButtonsKind::kScripted},
                                  {"gpiod", ButtonsKind::kGpiod}},
                                 &out->kind)) {
    t.SkipAll();
    return;
  }
  t.RejectKeysOfOtherKinds("kind", ButtonsKindName(out->kind),
                           {{"none", {}},
                            {"scripted", {"script"}},
                            {"gpiod",
                             {"chip", "start_line", "stop_line", "active_low", "bias",
                              "debounce_ms", "long_press_ms"}}});
  switch (out->kind) {
    case ButtonsKind::kNone:
      break;
    case ButtonsKind::kScripted:
      if (t.Require("script")) t.Path("script", PathKind::kAny, &out->script);
      break;
    case ButtonsKind::kGpiod:
      t.String("chip", &out->chip, false, 256);
      ReadGpioLine(t, "start_line", &out->start_line);
      ReadGpioLine(t, "stop_line", &out->stop_line);
      if (t.Has("start_line") && t.Has("stop_line") && out->start_line == out->stop_line) {
        t.Fail("stop_line", "is the same line as start_line");
      }
      t.Bool("active_low", &out->active_low);
      t.Choice("bias",
               {{hal::GpioBiasName(hal::GpioBias::kAsIs), hal::GpioBias::kAsIs},
                {hal::GpioBiasName(hal::GpioBias::kDisable), hal::GpioBias::kDisable},
                {hal::GpioBiasName(hal::GpioBias::kPullUp), hal::GpioBias::kPullUp},
                {hal::GpioBiasName(hal::GpioBias::kPullDown), hal::GpioBias::kPullDown}},
               &out->bias);
      t.Integer("debounce_ms", hal::kMinDebounceMs, hal::kMaxDebounceMs, &out->debounce_ms);
      t.Integer("long_press_ms", hal::kMinLongPressMs, hal::kMaxLongPressMs, &out->long_press_ms);
      if (out->long_press_ms <= out->debounce_ms) {
        t.Fail(t.Has("long_press_ms") ? "long_press_ms" : "debounce_ms",
               "long_press_ms " + std::to_string(out->long_press_ms) +
                   " must be more than debounce_ms " + std::to_string(out->debounce_ms));
      }
      break;
  }
}

void ReadRender(TableReader& t, RenderConfig* out) {
  if (t.Has("sink") && !t.Choice("sink",
                                 {{"none", RenderSinkKind::kNone},
                                  {"png", RenderSinkKind::kPng},
                                  {"kms", RenderSinkKind::kKms},
                                  {"wayland", RenderSinkKind::kWayland}},
                                 &out->sink)) {
    t.SkipAll();
    return;
  }
  t.RejectKeysOfOtherKinds(
      "sink", RenderSinkKindName(out->sink),
      {{"none", {}}, {"png", {"png_dir"}}, {"kms", {"kms_device"}}, {"wayland", {}}});
  using render::GlBackend;
  t.Choice("backend",
           {{GlBackendName(GlBackend::kAuto), GlBackend::kAuto},
            {GlBackendName(GlBackend::kEglDevice), GlBackend::kEglDevice},
            {GlBackendName(GlBackend::kEglSurfaceless), GlBackend::kEglSurfaceless},
            {GlBackendName(GlBackend::kOsMesa), GlBackend::kOsMesa}},
           &out->backend);
  if (out->sink == RenderSinkKind::kWayland && out->backend != GlBackend::kAuto) {
    t.Fail("backend",
           "only \"auto\" for sink = \"wayland\" (it draws through EGL on the "
           "compositor's display)");
  }
  using render::FigureLayout;
  t.Choice("layout",
           {{FigureLayoutName(FigureLayout::kSideBySide), FigureLayout::kSideBySide},
            {FigureLayoutName(FigureLayout::kSuperimposed), FigureLayout::kSuperimposed}},
           &out->layout);
  t.Integer("width", 16, 7680, &out->width);
  t.Integer("height", 16, 4320, &out->height);
  t.Integer("samples", 0, 16, &out->samples);
  t.Integer("every_n_ticks", 1, 1000, &out->every_n_ticks);
  using render::FigureStyle;
  t.Choice("figure",
           {{FigureStyleName(FigureStyle::kHuman), FigureStyle::kHuman},
            {FigureStyleName(FigureStyle::kCapsules), FigureStyle::kCapsules}},
           &out->figure);
  if (t.Has("bodies")) t.Path("bodies", PathKind::kAny, &out->bodies_dir);
  ReadBodyName(t, "therapist_body", &out->therapist_body);
  ReadSkinTone(t, "skin_tone", &out->therapist_skin_tone);
  if (out->sink == RenderSinkKind::kPng) {
    out->png_dir = (t.document().dir / "png").lexically_normal().string();
    t.Path("png_dir", PathKind::kAny, &out->png_dir);
  }
  if (out->sink == RenderSinkKind::kKms) t.Path("kms_device", PathKind::kAny, &out->kms_device);
}

void ReadRecord(TableReader& t, RecordConfig* out) {
  t.Bool("enabled", &out->enabled);
  t.Path("library", PathKind::kAny, &out->library);
  t.Number("countdown_s", Range::Closed(0, 60), &out->countdown_s);
  t.Number("seconds", Range::OpenClosed(0, 120), &out->seconds);
  t.Number("result_s", Range::Closed(0, 600), &out->result_s);
}

void ReadTracker(TableReader& t, BodySourceConfig* out) {
  t.Path("model", PathKind::kExistingFile, &out->tracker_model);
}

void ReadStore(TableReader& t, StoreConfig* out) {
  t.Path("database", PathKind::kAny, &out->database);
}

// [program]: a program file, or the program inline. The file's errors are ordered at the line of
// its `file` key.
void ReadProgram(TableReader& t, ProgramConfig* out, std::string* patient_id) {
  if (!t.Has("file")) {
    ReadProgramTable(t, out);
    return;
  }
  for (std::string_view key : {"name", "library", "exercise", "patient"}) {
    if (!t.Has(key)) continue;
    t.Fail(key, "not with program.file (the program file holds the program)");
    t.Node(key);
  }
  std::string path;
  if (!t.Path("file", PathKind::kExistingFile, &path)) return;
  std::vector<Error> errors;
  Result<ProgramFile> file = LoadProgramFile(path, &errors);
  if (!file) {
    t.log()->AddAll(errors, t.OrderLine("file"));
    return;
  }
  *out = std::move(file->program);
  if (!file->patient_id.empty()) *patient_id = file->patient_id;
}

void ReadKiosk(TableReader& t, KioskConfig* out) {
  if (t.Has("language")) ReadLanguageCode(t, "language", &out->language);
  t.Path("messages", PathKind::kAny, &out->messages_dir);
}

// Reads the optional section `key` of the root with `read`.
template <typename Section>
void ReadSection(TableReader& root, std::string_view key, void (*read)(TableReader&, Section*),
                 Section* out) {
  std::optional<TableReader> table = root.Table(key);
  if (!table) return;
  read(*table, out);
  table->Finish();
}

}  // namespace

Result<DaemonConfig> LoadDaemonConfig(const std::string& path, std::vector<Error>* all_errors) {
  ErrorLog log;
  DaemonConfig config;
  config.file = path;
  Result<TomlDocument> document = ParseTomlFile(path);
  if (!document) {
    log.Add(document.error(), document.error().line);
    return log.Conclude(std::move(config), all_errors);
  }
  TableReader root(document->root, "", *document, &log);
  config.render.bodies_dir = (document->dir / "bodies").lexically_normal().string();
  ReadSection(root, "loop", &ReadLoop, &config.loop);
  ReadSection(root, "session", &ReadSession, &config.session);
  ReadSection(root, "body_source", &ReadBodySource, &config.body_source);
  ReadSection(root, "buttons", &ReadButtons, &config.buttons);
  ReadSection(root, "render", &ReadRender, &config.render);
  ReadSection(root, "tracker", &ReadTracker, &config.body_source);
  ReadSection(root, "store", &ReadStore, &config.store);
  ReadSection(root, "record", &ReadRecord, &config.record);
  ReadSection(root, "uplink", &ReadUplinkTable, &config.uplink);
  ReadSection(root, "voice", &ReadVoiceTable, &config.voice);
  config.kiosk.messages_dir = (document->dir / "messages").lexically_normal().string();
  ReadSection(root, "kiosk", &ReadKiosk, &config.kiosk);
  if (root.Has("program")) {
    std::optional<TableReader> program = root.Table("program");
    if (program) {
      ReadProgram(*program, &config.program, &config.session.patient_id);
      program->Finish();
    }
  } else {
    root.Fail("program", "required table missing (a program needs at least one exercise)");
  }
  root.Finish();
  return log.Conclude(std::move(config), all_errors);
}

const std::string& TextLanguage(const DaemonConfig& config) {
  return config.program.language.empty() ? config.kiosk.language : config.program.language;
}

std::string_view BodySourceKindName(BodySourceKind kind) {
  switch (kind) {
    case BodySourceKind::kSimulated:
      return "simulated";
    case BodySourceKind::kReplay:
      return "replay";
    case BodySourceKind::kOpenNi:
      return "openni";
  }
  return "unknown";
}

std::string_view ButtonsKindName(ButtonsKind kind) {
  switch (kind) {
    case ButtonsKind::kNone:
      return "none";
    case ButtonsKind::kScripted:
      return "scripted";
    case ButtonsKind::kGpiod:
      return "gpiod";
  }
  return "unknown";
}

std::string_view RenderSinkKindName(RenderSinkKind kind) {
  switch (kind) {
    case RenderSinkKind::kNone:
      return "none";
    case RenderSinkKind::kPng:
      return "png";
    case RenderSinkKind::kKms:
      return "kms";
    case RenderSinkKind::kWayland:
      return "wayland";
  }
  return "unknown";
}

}  // namespace vt::config
