#include "config/daemon_config.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "config_files.h"
#include "test_paths.h"

namespace vt::config {
namespace {

namespace fs = std::filesystem;
using test::ConfigTestDir;
using test::FailsWith;
using test::kMinimalConfig;
using test::WriteConfig;
using test::WriteExercise;
using test::WriteFile;

std::string Normal(const fs::path& path) { return path.lexically_normal().string(); }

void ExpectDefaultCompliance(const motion::ComplianceSettings& c) {
  const motion::ComplianceSettings d;
  EXPECT_EQ(c.reaction_time_s, d.reaction_time_s);
  EXPECT_EQ(c.score_distance_m, d.score_distance_m);
  EXPECT_EQ(c.hold_tolerance_m, d.hold_tolerance_m);
  EXPECT_EQ(c.constraint_tolerance_m, d.constraint_tolerance_m);
  EXPECT_EQ(c.constraint_min_duration_s, d.constraint_min_duration_s);
  EXPECT_EQ(c.mirror, d.mirror);
}

void ExpectDefaultAdaptation(const motion::AdaptationSettings& a) {
  const motion::AdaptationSettings d;
  EXPECT_EQ(a.amplitude.enabled, d.amplitude.enabled);
  EXPECT_EQ(a.amplitude.compliance_m, d.amplitude.compliance_m);
  EXPECT_EQ(a.amplitude.min_fraction, d.amplitude.min_fraction);
  EXPECT_EQ(a.amplitude.max_step_down, d.amplitude.max_step_down);
  EXPECT_EQ(a.amplitude.step_up, d.amplitude.step_up);
  EXPECT_EQ(a.hold.enabled, d.hold.enabled);
  EXPECT_EQ(a.hold.threshold_m, d.hold.threshold_m);
  EXPECT_EQ(a.hold.shorten_factor, d.hold.shorten_factor);
  EXPECT_EQ(a.hold.min_fraction, d.hold.min_fraction);
  EXPECT_EQ(a.hold.step_up, d.hold.step_up);
  EXPECT_EQ(a.speed.enabled, d.speed.enabled);
  EXPECT_EQ(a.speed.threshold_m, d.speed.threshold_m);
  EXPECT_EQ(a.speed.step_down, d.speed.step_down);
  EXPECT_EQ(a.speed.min_fraction, d.speed.min_fraction);
  EXPECT_EQ(a.speed.step_up, d.speed.step_up);
  EXPECT_EQ(a.wait.enabled, d.wait.enabled);
  EXPECT_EQ(a.wait.good_performance, d.wait.good_performance);
  EXPECT_EQ(a.wait.poor_performance, d.wait.poor_performance);
  EXPECT_EQ(a.wait.step_s, d.wait.step_s);
  EXPECT_EQ(a.wait.min_s, d.wait.min_s);
  EXPECT_EQ(a.wait.max_s, d.wait.max_s);
}

// ---- The shipped configuration ----

TEST(DaemonConfig, ShippedDefaultLoadsAndRunsWithoutHardware) {
  const fs::path dir = vt::test::ConfigDir();
  const std::string path = (dir / "vtherapist.toml").string();
  const auto config = LoadDaemonConfig(path);
  ASSERT_TRUE(config.ok()) << config.error().Message();
  EXPECT_EQ(config->file, path);
  EXPECT_EQ(config->body_source.kind, BodySourceKind::kSimulated);
  EXPECT_EQ(config->body_source.patient_path, Normal(dir / "patients/healthy.toml"));
  EXPECT_EQ(config->body_source.patient.name, "healthy");
  EXPECT_EQ(config->buttons.kind, ButtonsKind::kScripted);
  EXPECT_EQ(config->buttons.script, Normal(dir / "buttons/start-once.txt"));
  EXPECT_EQ(config->render.sink, RenderSinkKind::kNone);
  EXPECT_EQ(config->store.database, "/var/lib/vtherapist/sessions.db");
  EXPECT_EQ(config->program.library, Normal(dir / "exercises"));
  ASSERT_EQ(config->program.exercises.size(), 1u);
  const ProgramExercise& exercise = config->program.exercises[0];
  EXPECT_EQ(exercise.entry.name, "shoulder-abduction-right");
  EXPECT_EQ(exercise.entry.demonstration,
            Normal(dir / "exercises/shoulder-abduction-right/demonstration.csv"));
  EXPECT_EQ(exercise.sets, 1);
  EXPECT_EQ(exercise.prescription.repetitions, 5);
  EXPECT_EQ(exercise.prescription.amplitude, 0.9);
  EXPECT_EQ(exercise.prescription.hold_s, 2.0);
  EXPECT_EQ(exercise.prescription.wait_s, 3.0);
  EXPECT_EQ(exercise.prescription.speed, 1.0);
}

// The shipped file writes out the defaults it documents; they must be the structs' own.
TEST(DaemonConfig, ShippedDefaultStatesTheStructDefaults) {
  const auto config = LoadDaemonConfig(vt::test::ConfigDir() + "/vtherapist.toml");
  ASSERT_TRUE(config.ok()) << config.error().Message();
  EXPECT_EQ(config->loop.rate_hz, LoopConfig{}.rate_hz);
  EXPECT_EQ(config->loop.own_core, LoopConfig{}.own_core);
  const SessionConfig session;
  EXPECT_EQ(config->session.countdown_s, session.countdown_s);
  EXPECT_EQ(config->session.rest_s, session.rest_s);
  EXPECT_EQ(config->session.done_s, session.done_s);
  EXPECT_EQ(config->session.patient_id, session.patient_id);
  EXPECT_EQ(config->session.auto_start, session.auto_start);
  EXPECT_EQ(config->render.width, RenderConfig{}.width);
  EXPECT_EQ(config->render.height, RenderConfig{}.height);
  EXPECT_EQ(config->render.every_n_ticks, RenderConfig{}.every_n_ticks);
  EXPECT_EQ(config->store.database, StoreConfig{}.database);
  ExpectDefaultCompliance(config->program.exercises[0].compliance);
  ExpectDefaultAdaptation(config->program.exercises[0].adaptation);
}

// ---- Defaults where a file is silent ----

TEST(DaemonConfig, SilentFileGivesTheStructDefaults) {
  const auto dir = ConfigTestDir();
  const auto config = LoadDaemonConfig(WriteConfig(dir, kMinimalConfig));
  ASSERT_TRUE(config.ok()) << config.error().Message();
  EXPECT_EQ(config->loop.rate_hz, 30.0);
  EXPECT_TRUE(config->loop.own_core);
  const SessionConfig session;
  EXPECT_EQ(config->session.countdown_s, 3.0);
  EXPECT_EQ(config->session.rest_s, 10.0);
  EXPECT_EQ(config->session.done_s, 15.0);
  EXPECT_EQ(config->session.patient_id, "demo");
  EXPECT_FALSE(config->session.auto_start);

  const BodySourceConfig& body = config->body_source;
  EXPECT_EQ(body.kind, BodySourceKind::kSimulated);
  EXPECT_EQ(body.patient_path, "");
  EXPECT_EQ(body.patient.name, motion::PatientProfile{}.name);
  EXPECT_EQ(body.patient.reachable_fraction, motion::PatientProfile{}.reachable_fraction);
  EXPECT_EQ(body.seed, motion::PatientProfile{}.seed);

  const ButtonsConfig buttons;
  EXPECT_EQ(config->buttons.kind, ButtonsKind::kNone);
  EXPECT_EQ(config->buttons.chip, buttons.chip);
  EXPECT_EQ(config->buttons.active_low, buttons.active_low);
  EXPECT_EQ(config->buttons.debounce_ms, 30);
  EXPECT_EQ(config->buttons.long_press_ms, 1500);

  EXPECT_EQ(config->render.sink, RenderSinkKind::kNone);
  EXPECT_EQ(config->render.width, 1280);
  EXPECT_EQ(config->render.height, 720);
  EXPECT_EQ(config->render.every_n_ticks, 1);
  EXPECT_EQ(config->render.png_dir, "");
  EXPECT_EQ(config->render.figure, render::FigureStyle::kHuman);
  EXPECT_EQ(config->render.bodies_dir, Normal(dir / "bodies"));
  EXPECT_EQ(config->render.therapist_body, "female_average");
  EXPECT_EQ(config->render.therapist_skin_tone, render::SkinTone::kMediumLight);
  EXPECT_EQ(config->program.patient_body, "male_average");
  EXPECT_EQ(config->store.database, "/var/lib/vtherapist/sessions.db");

  EXPECT_EQ(config->program.name, ProgramConfig{}.name);
  EXPECT_EQ(config->program.library, Normal(dir / "exercises"));
  ASSERT_EQ(config->program.exercises.size(), 1u);
  const ProgramExercise& exercise = config->program.exercises[0];
  const motion::Prescription prescription;
  EXPECT_EQ(exercise.sets, 1);
  EXPECT_EQ(exercise.prescription.amplitude, prescription.amplitude);
  EXPECT_EQ(exercise.prescription.hold_s, prescription.hold_s);
  EXPECT_EQ(exercise.prescription.wait_s, prescription.wait_s);
  EXPECT_EQ(exercise.prescription.speed, prescription.speed);
  EXPECT_EQ(exercise.prescription.repetitions, prescription.repetitions);
  ExpectDefaultCompliance(exercise.compliance);
  ExpectDefaultAdaptation(exercise.adaptation);
}

TEST(DaemonConfig, ReadsEverySectionAndTheExercisesInOrder) {
  const auto dir = ConfigTestDir();
  WriteExercise(dir, "lower");
  WriteFile(dir, "p/slow.toml", "speed_fraction = 0.5\nseed = 4\n");
  const auto path = WriteConfig(dir,
                                "[loop]\nrate_hz = 59.94\nown_core = false\n"
                                "[session]\ncountdown_s = 0\nrest_s = 20\ndone_s = 5.5\n"
                                "patient_id = \"p-017\"\nauto_start = true\n"
                                "[body_source]\nkind = \"simulated\"\npatient = \"p/slow.toml\"\n"
                                "[buttons]\nkind = \"gpiod\"\nchip = \"gpiochip2\"\n"
                                "start_line = \"START\"\nstop_line = 17\nactive_low = false\n"
                                "bias = \"pull-up\"\ndebounce_ms = 10\nlong_press_ms = 800\n"
                                "[render]\nsink = \"png\"\nwidth = 640\nheight = 480\n"
                                "every_n_ticks = 3\nbackend = \"osmesa\"\n"
                                "layout = \"superimposed\"\nsamples = 0\n"
                                "figure = \"capsules\"\nbodies = \"people\"\n"
                                "therapist_body = \"male_tall_muscular\"\nskin_tone = \"dark\"\n"
                                "[store]\ndatabase = \"/tmp/x.db\"\n"
                                "[program]\nname = \"Morning\"\n"
                                "[program.patient]\nbody = \"female_thin\"\n"
                                "skin_tone = \"medium-dark\"\n"
                                "[[program.exercise]]\nexercise = \"raise\"\nsets = 3\n"
                                "amplitude = 0.8\nhold_s = 1.5\nwait_s = 2\nspeed = 0.5\n"
                                "repetitions = 8\n"
                                "[program.exercise.compliance]\nmirror = true\n"
                                "hold_tolerance_m = 0.1\nreaction_time_s = 0.3\n"
                                "score_distance_m = 0.5\n"
                                "[program.exercise.adaptation.wait]\nenabled = false\nmax_s = 20\n"
                                "[[program.exercise]]\nexercise = \"lower\"\n");
  const auto config = LoadDaemonConfig(path);
  ASSERT_TRUE(config.ok()) << config.error().Message();
  EXPECT_EQ(config->loop.rate_hz, 59.94);
  EXPECT_FALSE(config->loop.own_core);
  EXPECT_EQ(config->session.countdown_s, 0.0);
  EXPECT_EQ(config->session.rest_s, 20.0);
  EXPECT_EQ(config->session.done_s, 5.5);
  EXPECT_EQ(config->session.patient_id, "p-017");
  EXPECT_TRUE(config->session.auto_start);
  EXPECT_EQ(config->body_source.patient.name, "slow");
  EXPECT_EQ(config->body_source.patient.speed_fraction, 0.5);
  EXPECT_EQ(config->body_source.seed, 4u);
  EXPECT_EQ(config->buttons.kind, ButtonsKind::kGpiod);
  EXPECT_EQ(config->buttons.chip, "gpiochip2");
  EXPECT_EQ(config->buttons.start_line, (hal::GpioLine{"START", -1}));
  EXPECT_EQ(config->buttons.stop_line, (hal::GpioLine{"", 17}));
  EXPECT_FALSE(config->buttons.active_low);
  EXPECT_EQ(config->buttons.bias, hal::GpioBias::kPullUp);
  EXPECT_EQ(config->buttons.debounce_ms, 10);
  EXPECT_EQ(config->buttons.long_press_ms, 800);
  EXPECT_EQ(config->render.sink, RenderSinkKind::kPng);
  EXPECT_EQ(config->render.width, 640);
  EXPECT_EQ(config->render.height, 480);
  EXPECT_EQ(config->render.every_n_ticks, 3);
  EXPECT_EQ(config->render.backend, render::GlBackend::kOsMesa);
  EXPECT_EQ(config->render.layout, render::FigureLayout::kSuperimposed);
  EXPECT_EQ(config->render.samples, 0);
  EXPECT_EQ(config->render.png_dir, Normal(dir / "png"));
  EXPECT_EQ(config->render.kms_device, "");
  EXPECT_EQ(config->render.figure, render::FigureStyle::kCapsules);
  EXPECT_EQ(config->render.bodies_dir, Normal(dir / "people"));
  EXPECT_EQ(config->render.therapist_body, "male_tall_muscular");
  EXPECT_EQ(config->render.therapist_skin_tone, render::SkinTone::kDark);
  EXPECT_EQ(config->program.patient_body, "female_thin");
  EXPECT_EQ(config->program.patient_skin_tone, render::SkinTone::kMediumDark);
  EXPECT_EQ(config->store.database, "/tmp/x.db");
  EXPECT_EQ(config->program.name, "Morning");
  ASSERT_EQ(config->program.exercises.size(), 2u);
  const ProgramExercise& first = config->program.exercises[0];
  EXPECT_EQ(first.entry.name, "raise");
  EXPECT_EQ(first.sets, 3);
  EXPECT_EQ(first.prescription.amplitude, 0.8);
  EXPECT_EQ(first.prescription.hold_s, 1.5);
  EXPECT_EQ(first.prescription.wait_s, 2.0);
  EXPECT_EQ(first.prescription.speed, 0.5);
  EXPECT_EQ(first.prescription.repetitions, 8);
  EXPECT_TRUE(first.compliance.mirror);
  EXPECT_EQ(first.compliance.hold_tolerance_m, 0.1);
  EXPECT_EQ(first.compliance.reaction_time_s, 0.3);
  EXPECT_EQ(first.compliance.score_distance_m, 0.5);
  EXPECT_FALSE(first.adaptation.wait.enabled);
  EXPECT_EQ(first.adaptation.wait.max_s, 20.0);
  EXPECT_EQ(first.adaptation.wait.min_s, motion::WaitAdaptationSettings{}.min_s);
  EXPECT_EQ(config->program.exercises[1].entry.name, "lower");
  ExpectDefaultAdaptation(config->program.exercises[1].adaptation);
}

TEST(DaemonConfig, BodySourceSeedReplacesTheProfilesSeed) {
  const auto dir = ConfigTestDir();
  WriteFile(dir, "p.toml", "seed = 4\n");
  const auto config = LoadDaemonConfig(WriteConfig(
      dir, std::string("[body_source]\npatient = \"p.toml\"\nseed = 99\n") + kMinimalConfig));
  ASSERT_TRUE(config.ok()) << config.error().Message();
  EXPECT_EQ(config->body_source.seed, 99u);
  EXPECT_EQ(config->body_source.patient.seed, 99u);
}

TEST(DaemonConfig, ReplayAndOpenNiSources) {
  const auto dir = ConfigTestDir();
  WriteFile(dir, "rec/a.csv", "");
  WriteFile(dir, "rec/b.oni", "");
  auto config = LoadDaemonConfig(WriteConfig(
      dir, std::string("[body_source]\nkind = \"replay\"\nfile = \"rec/a.csv\"\nloop = true\n") +
               kMinimalConfig));
  ASSERT_TRUE(config.ok()) << config.error().Message();
  EXPECT_EQ(config->body_source.kind, BodySourceKind::kReplay);
  EXPECT_EQ(config->body_source.file, Normal(dir / "rec/a.csv"));
  EXPECT_TRUE(config->body_source.loop);

  config = LoadDaemonConfig(WriteConfig(
      dir,
      std::string("[body_source]\nkind = \"openni\"\nuri = \"rec/b.oni\"\n") + kMinimalConfig));
  ASSERT_TRUE(config.ok()) << config.error().Message();
  EXPECT_EQ(config->body_source.uri, Normal(dir / "rec/b.oni"));

  // A device URI is not a path: passed on as written. Empty: the first device.
  config = LoadDaemonConfig(WriteConfig(
      dir,
      std::string("[body_source]\nkind = \"openni\"\nuri = \"freenect://0\"\n") + kMinimalConfig));
  ASSERT_TRUE(config.ok()) << config.error().Message();
  EXPECT_EQ(config->body_source.uri, "freenect://0");
  config = LoadDaemonConfig(
      WriteConfig(dir, std::string("[body_source]\nkind = \"openni\"\n") + kMinimalConfig));
  ASSERT_TRUE(config.ok()) << config.error().Message();
  EXPECT_EQ(config->body_source.uri, "");
  EXPECT_EQ(config->body_source.tracker_model, "");
}

TEST(DaemonConfig, RelativePathsAreResolvedAgainstTheConfigFilesDirectory) {
  const auto dir = ConfigTestDir();
  WriteFile(dir, "shared/patients/p.toml", "");
  WriteFile(dir, "etc/lib/raise/exercise.toml", "title = \"R\"\ndemonstration = \"d.csv\"\n");
  WriteFile(dir, "etc/lib/raise/d.csv", "");
  WriteFile(dir, "etc/vt.toml",
            "[body_source]\npatient = \"../shared/patients/p.toml\"\n"
            "[buttons]\nkind = \"scripted\"\nscript = \"b/s.txt\"\n"
            "[render]\nsink = \"png\"\npng_dir = \"frames\"\n"
            "[store]\ndatabase = \"db/sessions.db\"\n"
            "[program]\nlibrary = \"lib\"\n[[program.exercise]]\nexercise = \"raise\"\n");
  // Loaded by a relative path from elsewhere: what counts is where the file is, not the
  // working directory.
  const fs::path cwd = fs::current_path();
  fs::current_path(dir);
  const auto config = LoadDaemonConfig("etc/vt.toml");
  fs::current_path(cwd);
  ASSERT_TRUE(config.ok()) << config.error().Message();
  EXPECT_EQ(config->body_source.patient_path, Normal(dir / "shared/patients/p.toml"));
  EXPECT_EQ(config->buttons.script, Normal(dir / "etc/b/s.txt"));
  EXPECT_EQ(config->render.png_dir, Normal(dir / "etc/frames"));
  EXPECT_EQ(config->store.database, Normal(dir / "etc/db/sessions.db"));
  EXPECT_EQ(config->program.library, Normal(dir / "etc/lib"));
  EXPECT_EQ(config->program.exercises[0].entry.demonstration, Normal(dir / "etc/lib/raise/d.csv"));
}

// ---- Bad files: each error names the file, the key's line and the dotted key ----

struct BadCase {
  std::string text;
  int line;
  std::string reason;
};

void ExpectErrors(const std::vector<BadCase>& cases) {
  const auto dir = ConfigTestDir();
  for (const BadCase& c : cases) {
    SCOPED_TRACE(c.text);
    const auto path = WriteConfig(dir, c.text);
    EXPECT_TRUE(FailsWith(LoadDaemonConfig(path), path, c.line, c.reason));
  }
}

// kMinimalConfig after `head` (whose lines come first).
std::string With(const std::string& head) { return head + kMinimalConfig; }
// kMinimalConfig's exercise (table at line 3) followed by `tail` from line 5.
std::string Exercise(const std::string& tail) { return kMinimalConfig + tail; }

TEST(DaemonConfig, TheTrackersModelIsAFileBesideTheConfiguration) {
  const auto dir = ConfigTestDir();
  WriteFile(dir, "models/parts.forest", "");
  auto config = LoadDaemonConfig(WriteConfig(
      dir, std::string("[tracker]\nmodel = \"models/parts.forest\"\n") + kMinimalConfig));
  ASSERT_TRUE(config.ok()) << config.error().Message();
  EXPECT_EQ(config->body_source.tracker_model, Normal(dir / "models/parts.forest"));
  ExpectErrors({
      {With("[tracker]\nmodel = \"gone.forest\"\n"), 2,
       "tracker.model: \"" + Normal(dir / "gone.forest") + "\" does not exist"},
      {With("[tracker]\nmodle = \"gone.forest\"\n"), 2, "tracker.modle: unknown key"},
  });
}

TEST(DaemonConfig, UnknownKeysAreErrors) {
  ExpectErrors({
      {With("lop = 1\n"), 1, "lop: unknown key"},
      {With("[lop]\nrate_hz = 30\n"), 1, "lop: unknown key"},
      {With("[loop]\nrat_hz = 30\n"), 2, "loop.rat_hz: unknown key"},
      {With("[session]\ncount_down_s = 3\n"), 2, "session.count_down_s: unknown key"},
      {Exercise("amplitud = 0.5\n"), 5, "program.exercise[0].amplitud: unknown key"},
      {Exercise("[program.exercise.compliance]\nmirrored = true\n"), 6,
       "program.exercise[0].compliance.mirrored: unknown key"},
      {Exercise("[program.exercise.adaptation.hold]\ntreshold_m = 0.1\n"), 6,
       "program.exercise[0].adaptation.hold.treshold_m: unknown key"},
      {Exercise("[program.exercise.adaptation.pace]\nenabled = true\n"), 5,
       "program.exercise[0].adaptation.pace: unknown key"},
      {"[program]\nlibary = \"x\"\n[[program.exercise]]\nexercise = \"raise\"\n", 2,
       "program.libary: unknown key"},
  });
}

TEST(DaemonConfig, WrongTypesAreErrors) {
  ExpectErrors({
      {With("[loop]\nrate_hz = \"30\"\n"), 2, "loop.rate_hz: expected a number, got a string"},
      {With("[loop]\nown_core = \"yes\"\n"), 2, "loop.own_core: expected a boolean, got a string"},
      {With("[session]\nauto_start = 1\n"), 2,
       "session.auto_start: expected a boolean, got an integer"},
      {With("[session]\npatient_id = 17\n"), 2,
       "session.patient_id: expected a string, got an integer"},
      {With("loop = 30\n"), 1, "loop: expected a table, got an integer"},
      {Exercise("repetitions = 2.5\n"), 5,
       "program.exercise[0].repetitions: expected an integer, got a float"},
      {Exercise("compliance = true\n"), 5,
       "program.exercise[0].compliance: expected a table, got a boolean"},
      {"[program]\nexercise = \"raise\"\n", 2,
       "program.exercise: expected an array of tables, got a string"},
      {"[program]\nexercise = [1]\n", 2, "program.exercise[0]: expected a table, got an integer"},
      {With("[buttons]\nkind = \"gpiod\"\nstart_line = 1\nstop_line = 2.5\n"), 4,
       "buttons.stop_line: expected a line name (a string) or offset (an integer), got a float"},
  });
}

TEST(DaemonConfig, ValuesOutsideTheirRangesAreErrors) {
  ExpectErrors({
      {With("[loop]\nrate_hz = 500\n"), 2, "loop.rate_hz: 500 is outside [1, 240]"},
      {With("[loop]\nrate_hz = 0.5\n"), 2, "loop.rate_hz: 0.5 is outside [1, 240]"},
      {With("[loop]\nrate_hz = inf\n"), 2, "loop.rate_hz: inf is not a finite number"},
      {With("[session]\nrest_s = -1\n"), 2, "session.rest_s: -1 is outside [0, 600]"},
      {With("[session]\npatient_id = \"\"\n"), 2, "session.patient_id: must not be empty"},
      {Exercise("amplitude = 1.5\n"), 5, "program.exercise[0].amplitude: 1.5 is outside (0, 1]"},
      {Exercise("amplitude = 0\n"), 5, "program.exercise[0].amplitude: 0 is outside (0, 1]"},
      {Exercise("speed = 0.05\n"), 5, "program.exercise[0].speed: 0.05 is outside [0.1, 3]"},
      {Exercise("repetitions = 0\n"), 5, "program.exercise[0].repetitions: 0 is outside [1, 100]"},
      {Exercise("sets = 21\n"), 5, "program.exercise[0].sets: 21 is outside [1, 20]"},
      {Exercise("hold_s = -2\n"), 5, "program.exercise[0].hold_s: -2 is outside [0, 60]"},
      {Exercise("[program.exercise.compliance]\nhold_tolerance_m = 0\n"), 6,
       "program.exercise[0].compliance.hold_tolerance_m: 0 is outside (0, 1]"},
      {Exercise("[program.exercise.adaptation.amplitude]\nmin_fraction = 1.1\n"), 6,
       "program.exercise[0].adaptation.amplitude.min_fraction: 1.1 is outside (0, 1]"},
      {Exercise("[program.exercise.adaptation.wait]\nmin_s = 12\n"), 6,
       "program.exercise[0].adaptation.wait.min_s: min_s 12 is above max_s 10"},
      {Exercise("[program.exercise.adaptation.wait]\ngood_performance = 0.4\n"), 6,
       "program.exercise[0].adaptation.wait.good_performance: poor_performance 0.5 is above "
       "good_performance 0.4"},
      {With("[render]\nwidth = 8\n"), 2, "render.width: 8 is outside [16, 7680]"},
      {With("[render]\nevery_n_ticks = 0\n"), 2, "render.every_n_ticks: 0 is outside [1, 1000]"},
      {With("[render]\nsamples = 17\n"), 2, "render.samples: 17 is outside [0, 16]"},
      {With("[buttons]\nkind = \"gpiod\"\nstart_line = 1\nstop_line = 2\ndebounce_ms = 600\n"), 5,
       "buttons.debounce_ms: 600 is outside [1, 500]"},
      {With("[buttons]\nkind = \"gpiod\"\nstart_line = 1\nstop_line = 2\n"
            "debounce_ms = 200\nlong_press_ms = 150\n"),
       6, "buttons.long_press_ms: long_press_ms 150 must be more than debounce_ms 200"},
      {With("[buttons]\nkind = \"gpiod\"\nstart_line = 1\nstop_line = 5000\n"), 4,
       "buttons.stop_line: 5000 is outside [0, 4095]"},
      {With("[buttons]\nkind = \"gpiod\"\nstart_line = \"B\"\nstop_line = \"B\"\n"), 4,
       "buttons.stop_line: is the same line as start_line"},
      {With("[body_source]\nseed = -3\n"), 2,
       "body_source.seed: -3 is outside [0, 9223372036854775807]"},
  });
}

TEST(DaemonConfig, UnknownEnumValuesAreErrors) {
  ExpectErrors({
      {With("[body_source]\nkind = \"kinect\"\n"), 2,
       "body_source.kind: \"kinect\" is not one of \"simulated\", \"replay\", \"openni\""},
      {With("[buttons]\nkind = \"usb\"\n"), 2,
       "buttons.kind: \"usb\" is not one of \"none\", \"scripted\", \"gpiod\""},
      {With("[voice]\noutput = \"speaker\"\n"), 2,
       "voice.output: \"speaker\" is not one of \"alsa\", \"wav\""},
      {With("[voice]\nlanguage = \"EN\"\n"), 2,
       "voice.language: \"EN\" is not a language code like \"en\" or \"en-us\""},
      {With("[voice]\nvolume = 2\n"), 2, "voice.volume: 2 is outside [0, 1]"},
      {With("[render]\nfigure = \"stick\"\n"), 2,
       "render.figure: \"stick\" is not one of \"human\", \"capsules\""},
      {With("[render]\nskin_tone = \"olive\"\n"), 2,
       "render.skin_tone: \"olive\" is not one of \"light\", \"medium-light\", \"medium\", "
       "\"medium-dark\", \"dark\""},
      {With("[render]\ntherapist_body = \"male_average+male_heavy@0.5\"\n"), 2,
       "render.therapist_body: \"male_average+male_heavy@0.5\" is a blend; an avatar is one body"},
      {With("[buttons]\nkind = \"gpiod\"\nstart_line = 1\nstop_line = 2\nbias = \"up\"\n"), 5,
       "buttons.bias: \"up\" is not one of \"as-is\", \"disable\", \"pull-up\", \"pull-down\""},
      {With("[render]\nsink = \"x11\"\n"), 2,
       "render.sink: \"x11\" is not one of \"none\", \"png\", \"kms\", \"wayland\""},
      {With("[render]\nbackend = \"vulkan\"\n"), 2,
       "render.backend: \"vulkan\" is not one of \"auto\", \"egl-device\", \"egl-surfaceless\", "
       "\"osmesa\""},
      {With("[render]\nlayout = \"stacked\"\n"), 2,
       "render.layout: \"stacked\" is not one of \"side-by-side\", \"superimposed\""},
  });
}

TEST(DaemonConfig, BadKindGivesOneErrorNotOnePerKey) {
  const auto dir = ConfigTestDir();
  const auto path =
      WriteConfig(dir, With("[body_source]\nkind = \"kinect\"\nfile = \"x.csv\"\nuri = \"\"\n"));
  std::vector<Error> errors;
  EXPECT_FALSE(LoadDaemonConfig(path, &errors).ok());
  EXPECT_EQ(errors.size(), 1u);
}

TEST(DaemonConfig, KeysOfAnotherKindAreErrors) {
  ExpectErrors({
      {With("[body_source]\nkind = \"simulated\"\nfile = \"x.csv\"\n"), 3,
       "body_source.file: only for kind = \"replay\" (kind is \"simulated\")"},
      {With("[body_source]\nuri = \"\"\n"), 2,
       "body_source.uri: only for kind = \"openni\" (kind is \"simulated\")"},
      {With("[body_source]\nkind = \"replay\"\nfile = \"exercises/raise/demo.csv\"\n"
            "patient = \"p.toml\"\n"),
       4, "body_source.patient: only for kind = \"simulated\" (kind is \"replay\")"},
      {With("[buttons]\nscript = \"s.txt\"\n"), 2,
       "buttons.script: only for kind = \"scripted\" (kind is \"none\")"},
      {With("[buttons]\nkind = \"scripted\"\nscript = \"s.txt\"\nchip = \"gpiochip0\"\n"), 4,
       "buttons.chip: only for kind = \"gpiod\" (kind is \"scripted\")"},
      {With("[render]\npng_dir = \"frames\"\n"), 2,
       "render.png_dir: only for sink = \"png\" (sink is \"none\")"},
      {With("[render]\nsink = \"png\"\nkms_device = \"/dev/dri/card0\"\n"), 3,
       "render.kms_device: only for sink = \"kms\" (sink is \"png\")"},
      {With("[render]\nsink = \"wayland\"\nkms_device = \"/dev/dri/card0\"\n"), 3,
       "render.kms_device: only for sink = \"kms\" (sink is \"wayland\")"},
      // The wayland sink draws through EGL on the compositor's display, whatever the back end.
      {With("[render]\nsink = \"wayland\"\nbackend = \"osmesa\"\n"), 3,
       "render.backend: only \"auto\" for sink = \"wayland\" (it draws through EGL on the "
       "compositor's display)"},
  });
}

TEST(DaemonConfig, MissingRequiredKeysAndFilesAreErrors) {
  const auto dir = ConfigTestDir();
  ExpectErrors({
      {With("[body_source]\nkind = \"replay\"\n"), 1, "body_source.file: required key missing"},
      {With("[body_source]\nkind = \"replay\"\nfile = \"gone.csv\"\n"), 3,
       "body_source.file: \"" + Normal(dir / "gone.csv") + "\" does not exist"},
      {With("[body_source]\npatient = \"patients/gone.toml\"\n"), 2,
       "body_source.patient: \"" + Normal(dir / "patients/gone.toml") + "\" does not exist"},
      {With("[body_source]\nkind = \"openni\"\nuri = \"gone.oni\"\n"), 3,
       "body_source.uri: \"" + Normal(dir / "gone.oni") + "\" does not exist"},
      {With("[buttons]\nkind = \"scripted\"\n"), 1, "buttons.script: required key missing"},
      {With("[buttons]\nkind = \"gpiod\"\nstop_line = 2\n"), 1,
       "buttons.start_line: required key missing"},
      {"[program]\n[[program.exercise]]\nsets = 2\n", 2,
       "program.exercise[0].exercise: required key missing"},
  });
}

TEST(DaemonConfig, MissingOrEmptyProgramIsAnError) {
  ExpectErrors({
      {"", 0, "program: required table missing (a program needs at least one exercise)"},
      {"[program]\nname = \"Empty\"\n", 1,
       "program.exercise: the program has no exercises (add a [[program.exercise]] table)"},
      {"[program]\nexercise = []\n", 2,
       "program.exercise: the program has no exercises (add a [[program.exercise]] table)"},
  });
}

TEST(DaemonConfig, MissingExerciseFolderIsReportedAtTheProgramEntry) {
  const auto dir = ConfigTestDir();
  ExpectErrors({
      {"[program]\n[[program.exercise]]\nexercise = \"raise\"\n[[program.exercise]]\n"
       "exercise = \"jump\"\n",
       5,
       "program.exercise[1].exercise: no exercise \"jump\" in the library \"" +
           Normal(dir / "exercises") + "\" (no such folder)"},
      {"[program]\nlibrary = \"nowhere\"\n[[program.exercise]]\nexercise = \"raise\"\n", 2,
       "program.library: \"" + Normal(dir / "nowhere") + "\" is not a directory"},
      {"[program]\n[[program.exercise]]\nexercise = \"../raise\"\n", 3,
       "program.exercise[0].exercise: an exercise name is one folder name, without '/'"},
  });
}

TEST(DaemonConfig, BadExerciseEntryIsReportedInItsOwnFile) {
  const auto dir = ConfigTestDir();
  const auto path = WriteConfig(dir, kMinimalConfig);
  const auto entry = WriteFile(dir, "exercises/raise/exercise.toml",
                               "title = \"Raise\"\ndemonstration = \"demo.csv\"\ncolour = 1\n");
  EXPECT_TRUE(FailsWith(LoadDaemonConfig(path), entry, 3, "colour: unknown key"));

  WriteFile(dir, "exercises/raise/exercise.toml", "title = \"Raise\"\ndemonstration = \"x.csv\"\n");
  EXPECT_TRUE(
      FailsWith(LoadDaemonConfig(path), entry, 2,
                "demonstration: \"" + Normal(dir / "exercises/raise/x.csv") + "\" does not exist"));
}

TEST(DaemonConfig, BadPatientProfileIsReportedInItsOwnFile) {
  const auto dir = ConfigTestDir();
  const auto profile = WriteFile(dir, "p.toml", "# slow\nspeed_fraction = 2\n");
  const auto path = WriteConfig(dir, With("[body_source]\npatient = \"p.toml\"\n"));
  EXPECT_TRUE(
      FailsWith(LoadDaemonConfig(path), Normal(profile), 2, "speed_fraction: 2 is outside (0, 1]"));
}

TEST(DaemonConfig, SyntaxErrorGivesTheParsersLineAndDescription) {
  const auto dir = ConfigTestDir();
  for (const char* text : {"[loop]\nrate_hz = = 30\n", "[loop]\nrate_hz = 30\nrate_hz = 31\n",
                           "[loop]\n[loop]\n", "[loop\n"}) {
    SCOPED_TRACE(text);
    const auto path = WriteConfig(dir, text);
    const auto config = LoadDaemonConfig(path);
    ASSERT_FALSE(config.ok());
    EXPECT_EQ(config.error().file, path);
    EXPECT_GE(config.error().line, 1);
    EXPECT_FALSE(config.error().reason.empty());
  }
  const auto path = WriteConfig(dir, "[loop]\nrate_hz = = 30\n");
  EXPECT_EQ(LoadDaemonConfig(path).error().line, 2);
}

TEST(DaemonConfig, MissingFileIsAnErrorWithoutLine) {
  const auto dir = ConfigTestDir();
  const std::string path = (dir / "absent.toml").string();
  EXPECT_TRUE(FailsWith(LoadDaemonConfig(path), path, 0, "no such file"));
  EXPECT_TRUE(
      FailsWith(LoadDaemonConfig(dir.string()), dir.string(), 0, "is a directory, not a file"));
  if (fs::exists("/dev/null")) {
    EXPECT_TRUE(FailsWith(LoadDaemonConfig("/dev/null"), "/dev/null", 0, "is not a regular file"));
  }
  const std::string huge = WriteFile(dir, "huge.toml", std::string(2 << 20, '#'));
  EXPECT_TRUE(FailsWith(LoadDaemonConfig(huge), huge, 0,
                        "is 2097152 bytes, more than a configuration file's 1048576"));
}

TEST(DaemonConfig, ReturnsTheEarliestErrorAndListsAllInFileOrder) {
  const auto dir = ConfigTestDir();
  WriteFile(dir, "p.toml", "lag_s = 11\n");
  const auto path = WriteConfig(dir,
                                "[session]\n"             // 1
                                "rest_s = -1\n"           // 2
                                "zzz = 0\n"               // 3
                                "[body_source]\n"         // 4
                                "patient = \"p.toml\"\n"  // 5
                                "[program]\n"             // 6
                                "[[program.exercise]]\n"  // 7
                                "exercise = \"raise\"\n"  // 8
                                "amplitude = 2\n");       // 9
  std::vector<Error> errors;
  const auto config = LoadDaemonConfig(path, &errors);
  EXPECT_TRUE(FailsWith(config, path, 2, "session.rest_s: -1 is outside [0, 600]"));
  ASSERT_EQ(errors.size(), 4u);
  EXPECT_EQ(errors[1].Message(), path + ":3: session.zzz: unknown key");
  EXPECT_EQ(errors[2].Message(), Normal(dir / "p.toml") + ":1: lag_s: 11 is outside [0, 10]");
  EXPECT_EQ(errors[3].Message(), path + ":9: program.exercise[0].amplitude: 2 is outside (0, 1]");
}

TEST(DaemonConfig, KindNamesMatchTheFilesSpelling) {
  EXPECT_EQ(BodySourceKindName(BodySourceKind::kOpenNi), "openni");
  EXPECT_EQ(ButtonsKindName(ButtonsKind::kScripted), "scripted");
  EXPECT_EQ(hal::GpioBiasName(hal::GpioBias::kPullDown), "pull-down");
  EXPECT_EQ(RenderSinkKindName(RenderSinkKind::kKms), "kms");
  EXPECT_EQ(RenderSinkKindName(RenderSinkKind::kWayland), "wayland");
}

}  // namespace
}  // namespace vt::config
