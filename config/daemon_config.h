// The daemon's configuration: one TOML file (the embedded default is config/vtherapist.toml;
// the service reads /etc/vtherapist/vtherapist.toml, `--config` overrides). A schema checks
// every key and range; unknown keys are errors, so a typo never falls back to a default
// silently. Relative paths are resolved against the configuration file's directory.
//
// Sections, keys, ranges and defaults (every key is optional unless it says "required"):
//   [loop]         rate_hz [1, 240] Hz = 30, own_core = true (on the real clock with two or more
//                  cores the loop's thread keeps one to itself; base/loop_core.h)
//   [session]      countdown_s [0, 60] = 3, rest_s [0, 600] = 10 (between exercises),
//                  done_s [0, 600] = 15 (score screen before idle), patient_id (1..64 bytes)
//                  = "demo", auto_start = false
//   [body_source]  kind = "simulated" (default) | "replay" | "openni"; keys of another kind are
//                  errors.
//                  simulated: patient = path of a profile TOML (default: a healthy profile,
//                  motion::PatientProfile's defaults), seed [0, 2^63 - 1] (default: the
//                  profile's seed; when set it replaces the profile's)
//                  replay: file = skeleton-stream CSV (required, must exist), loop = false
//                  openni: uri = "" (a device URI, or a .oni recording whose relative path is
//                  resolved and which must exist; empty: the first device found)
//   [buttons]      kind = "none" (default) | "scripted" | "gpiod"; keys of another kind are
//                  errors.
//                  scripted: script = path (required; read by the backend)
//                  gpiod: chip = "gpiochip0", start_line and stop_line (required; a line name
//                  or an offset in [0, 4095]; different), active_low = true, bias = "as-is" |
//                  "disable" | "pull-up" | "pull-down" (default "as-is"), debounce_ms [1, 500]
//                  = 30, long_press_ms [100, 60000] = 1500 (more than debounce_ms)
//   [render]       sink = "none" (default) | "png" | "kms" | "wayland", backend = "auto" |
//                  "egl-device" | "egl-surfaceless" | "osmesa" (sink "wayland": "auto" only, it
//                  draws through EGL on the compositor's display), layout = "side-by-side" |
//                  "superimposed",
//                  width [16, 7680] = 1280, height [16, 4320] = 720, samples [0, 16] = 0,
//                  every_n_ticks [1, 1000] = 1, figure = "human" | "capsules", bodies =
//                  "bodies" (folder of the avatars' <name>_lowpoly.glb), therapist_body =
//                  "female_average", skin_tone = "light" | "medium-light" (default) | "medium" |
//                  "medium-dark" | "dark" (the therapist's); png only: png_dir = "png"; kms only:
//                  kms_device = "" (the first card with a display); wayland: no key of its own
//                  (the compositor is $WAYLAND_DISPLAY). The patient's body and skin
//                  tone come from the program's [patient] table (config/program_file.h).
//   [tracker]      model = path of the depth tracker's body-part model (must exist; default
//                  none: the model fit alone); used by the openni body source
//   [store]        database = "/var/lib/vtherapist/sessions.db" (the daemon's --db overrides)
//   [record]       enabled = true, library = "/var/lib/vtherapist/exercises", countdown_s
//                  [0, 60] = 3, seconds (0, 120] = 20, result_s [0, 600] = 10
//   [uplink]       results to the clinic, off by default: config/uplink_config.h
//   [kiosk]        language = "en" (the screen's and the voice's language code, a program's
//                  own `language` replaces it; one the catalogue lacks shows English), messages
//                  = "messages" (the message catalogue's folder: config/message_catalogue.h)
//   [voice]        spoken guidance, off by default: config/voice_config.h
//   [program]      required; either file = a program file (config/program_file.h: the
//                  patient's program, with its own name, library and exercises; its patient_id,
//                  when given, replaces [session] patient_id) and no other key, or the program
//                  inline: name (1..200 bytes) = "program", library = "exercises" (folder of
//                  the exercise library)
//   [[program.exercise]]  at least one; in order:
//                  exercise = a folder name under the library (required), sets [1, 20] = 1,
//                  amplitude (0, 1] = 1, hold_s [0, 60] = 0, wait_s [0, 300] = 0,
//                  speed [0.1, 3] = 1, repetitions [1, 100] = 1 (motion::Prescription; a key
//                  left out takes the library entry's [prescription] first)
//     [program.exercise.compliance]  motion::ComplianceSettings, defaults from the struct
//                  (motion/compliance_settings.h): reaction_time_s [0, 5], hold_tolerance_m
//                  (0, 1], constraint_tolerance_m (0, 1], constraint_min_duration_s [0, 10],
//                  score_distance_m (0, 2], mirror
//     [program.exercise.adaptation.amplitude|hold|speed|wait]  motion::AdaptationSettings,
//                  defaults from the structs (motion/adaptation_settings.h):
//                  amplitude: enabled, compliance_m (0, 1], min_fraction (0, 1],
//                  max_step_down [0, 1], step_up [0, 1]
//                  hold: enabled, threshold_m (0, 1], shorten_factor (0, 1], min_fraction
//                  [0, 1], step_up [0, 1]
//                  speed: enabled, threshold_m (0, 1], step_down [0, 1], min_fraction (0, 1],
//                  step_up [0, 1]
//                  wait: enabled, good_performance [0, 1], poor_performance [0, 1] (not above
//                  good_performance), step_s [0, 60], min_s [0, 600], max_s [0, 600] (not
//                  below min_s)
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "base/result.h"
#include "config/exercise_library.h"
#include "config/program_file.h"
#include "config/uplink_config.h"
#include "config/voice_config.h"
#include "hal/button_debouncer.h"
#include "hal/gpio_options.h"
#include "motion/adaptation_settings.h"
#include "motion/compliance_settings.h"
#include "motion/parameterized_player.h"
#include "motion/patient_profile.h"
#include "render/render_options.h"

namespace vt::config {

// The fixed-rate loop.
struct LoopConfig {
  // Ticks per second, [1, 240]; 30 matches the sensor's frame rate.
  double rate_hz = 30.0;
  // On the real clock, with two or more cores, the loop's thread keeps one core to itself and the
  // display, store and speech threads run on the others (base/loop_core.h). Read at start.
  bool own_core = true;
};

// The session state machine's timing and identity.
struct SessionConfig {
  // Countdown shown after start before the first repetition, seconds, [0, 60].
  double countdown_s = 3.0;
  // Rest between exercises of the program, seconds, [0, 600].
  double rest_s = 10.0;
  // How long the score screen stays before the unit returns to idle, seconds, [0, 600].
  double done_s = 15.0;
  // Whose results the store records, 1..64 bytes.
  std::string patient_id = "demo";
  // Start the program at once without a button press (unattended demos, tests).
  bool auto_start = false;
};

// Where the patient's skeleton frames come from ([body_source] kind).
enum class BodySourceKind {
  kSimulated,  // a simulated patient following the therapist (no hardware)
  kReplay,     // a recorded skeleton stream
  kOpenNi,     // an OpenNI2 depth device or .oni recording, with the project's tracker
};

// [body_source]: the backend and its settings; only the chosen kind's fields are set.
struct BodySourceConfig {
  BodySourceKind kind = BodySourceKind::kSimulated;
  // simulated: the profile file (absolute; empty when `patient` was not set) and the profile
  // read from it (the defaults when not set), its seed replaced by `seed` when that was set.
  std::string patient_path;
  motion::PatientProfile patient;
  // simulated: the seed of the simulation's noise (the profile's when not set).
  uint64_t seed = 1;
  // replay: the skeleton-stream CSV (absolute), and whether it starts over at its end.
  std::string file;
  bool loop = false;
  // openni: the device URI, or an absolute .oni path; empty opens the first device.
  std::string uri;
  // [tracker] model: the depth tracker's body-part model (absolute; `vtherapist train-parts`),
  // or empty for the model fit alone. Used by the openni kind.
  std::string tracker_model;
};

// Where start and stop presses come from ([buttons] kind).
enum class ButtonsKind {
  kNone,      // no buttons: sessions start only with auto_start
  kScripted,  // presses read from a script (development, tests)
  kGpiod,     // two GPIO lines through libgpiod
};

// [buttons]: the backend and its settings; only the chosen kind's fields are read. The gpiod
// wiring (chip, start_line, stop_line, active_low, bias) is hal's own option type, filled here
// directly: its ranges and defaults are defined once, in hal/gpio_options.h.
struct ButtonsConfig : hal::GpioButtonWiring {
  ButtonsKind kind = ButtonsKind::kNone;
  // scripted: the script of presses (absolute; not checked here, the backend reads it).
  std::string script;
  // Debounce time, ms in [1, 500], and the hold that makes a long press, ms in [100, 60000] and
  // above debounce_ms: hal/button_debouncer.h's defaults and ranges.
  int debounce_ms = hal::kDefaultDebounceMs;
  int long_press_ms = hal::kDefaultLongPressMs;
};

// Where rendered frames go ([render] sink).
enum class RenderSinkKind {
  kNone,     // render nothing (headless tests, no display)
  kPng,      // numbered PNG files in png_dir
  kKms,      // the kiosk display through DRM/KMS
  kWayland,  // a fullscreen window under a Wayland compositor (cage: the kiosk session)
};

// [render]: the frame sink, the GL back end, and the frames' size, look and rate.
// The back end and layout are render's own types (render/render_options.h), filled directly.
struct RenderConfig {
  RenderSinkKind sink = RenderSinkKind::kNone;
  render::GlBackend backend = render::GlBackend::kAuto;
  render::FigureLayout layout = render::FigureLayout::kSideBySide;
  // Frame size, pixels: width [16, 7680], height [16, 4320].
  int width = render::kKioskWidth;
  int height = render::kKioskHeight;
  // Multisample anti-aliasing samples, [0, 16] (0: none): render::kKioskSamples by default.
  int samples = render::kKioskSamples;
  // png: where frames are written (absolute; default <config dir>/png; created at start).
  // Empty for the other sinks.
  std::string png_dir;
  // kms: the DRM card ("/dev/dri/card0"); empty: the first card with a connected display.
  std::string kms_device;
  // Render one tick in this many, [1, 1000] (1: every tick).
  int every_n_ticks = 1;
  // The therapist and the patient as human bodies (issue #20) or as capsules.
  render::FigureStyle figure = render::FigureStyle::kHuman;
  // The avatars' bodies (absolute; default <config dir>/bodies): <name>_lowpoly.glb.
  std::string bodies_dir;
  std::string therapist_body = std::string(render::kDefaultTherapistBody);
  render::SkinTone therapist_skin_tone = render::SkinTone::kMediumLight;

  bool operator==(const RenderConfig&) const = default;
};

// [store]: where session results are kept.
struct StoreConfig {
  // The session database (absolute); the daemon's --db overrides it.
  std::string database = "/var/lib/vtherapist/sessions.db";
};

// A whole, validated configuration: every section, defaults where the file is silent.
// [record]: recording an exercise by demonstration on the unit, entered by a long START press
// while idle (issue #8). The capture goes into the library entry "recorded-<date>-<time>".
struct RecordConfig {
  bool enabled = true;
  // Where recorded exercises are saved (absolute; created at the first save). Not the shipped
  // library, which a hardened unit cannot write.
  std::string library = "/var/lib/vtherapist/exercises";
  // Before the capture starts, seconds [0, 60]; the longest capture, seconds (0, 120] (a START
  // press ends it earlier).
  double countdown_s = 3;
  double seconds = 20;
  // How long the result screen stays, seconds [0, 600].
  double result_s = 10;
};

// [kiosk]: the language the unit shows and speaks.
struct KioskConfig {
  // The unit's language code ("en", "de", "es", "fr"); a program's `language` replaces it.
  std::string language = "en";
  // The message catalogue's folder (absolute; default <config dir>/messages).
  std::string messages_dir;

  bool operator==(const KioskConfig&) const = default;
};

struct DaemonConfig {
  // The file it was read from, as given.
  std::string file;
  LoopConfig loop;
  SessionConfig session;
  BodySourceConfig body_source;
  ButtonsConfig buttons;
  RenderConfig render;
  StoreConfig store;
  RecordConfig record;
  ProgramConfig program;
  UplinkConfig uplink;  // [uplink], config/uplink_config.h
  VoiceConfig voice;    // [voice], config/voice_config.h
  KioskConfig kiosk;    // [kiosk]
};

// The language the session's texts are in: the program's, else the unit's [kiosk] language.
const std::string& TextLanguage(const DaemonConfig& config);

// Reads and validates the configuration at `path`, with the patient profile and the exercise
// entries it names. Errors carry the file, the key's line and a reason starting with the dotted
// key ("program.exercise[0].amplitude: 1.5 is outside (0, 1]"); an error in a named file (a
// profile, an exercise.toml) carries that file and line. Every error is collected: the one
// returned is the earliest in `path` (errors of a named file count at the key that names it);
// `all_errors` (may be null) receives all of them in that order. Pure apart from reading files,
// so a caller can load a new file and keep the old configuration when it fails (SIGHUP).
Result<DaemonConfig> LoadDaemonConfig(const std::string& path,
                                      std::vector<Error>* all_errors = nullptr);

// "simulated", "replay", "openni" and the like: the spellings the file uses.
std::string_view BodySourceKindName(BodySourceKind kind);
std::string_view ButtonsKindName(ButtonsKind kind);
std::string_view RenderSinkKindName(RenderSinkKind kind);
// "auto", "egl-device", "egl-surfaceless", "osmesa".

}  // namespace vt::config
