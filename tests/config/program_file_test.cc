// Per-patient program files: read on their own and through the daemon's [program] file, their
// errors naming the program file and line, and the library entry's default prescription filling
// what a program leaves out. Plus the shipped programs and the entry writer's round trip.
#include "config/program_file.h"

#include <gtest/gtest.h>

#include "config/daemon_config.h"
#include "config/exercise_entry_writer.h"
#include "config_files.h"
#include "test_paths.h"

namespace vt::config {
namespace {

using test::ConfigTestDir;
using test::FailsWith;
using test::WriteConfig;
using test::WriteFile;

constexpr char kProgram[] =
    "patient_id = \"p-017\"\n"      // 1
    "name = \"Morning\"\n"          // 2
    "library = \"../exercises\"\n"  // 3
    "[[exercise]]\n"                // 4
    "exercise = \"raise\"\n"        // 5
    "repetitions = 8\n"             // 6
    "[exercise.compliance]\n"       // 7
    "mirror = true\n"               // 8
    "[[exercise]]\n"                // 9
    "exercise = \"raise\"\n"        // 10
    "amplitude = 0.7\n";            // 11

TEST(ProgramFile, ReadsAPatientsProgram) {
  const auto dir = ConfigTestDir();
  WriteConfig(dir, "");  // the library with "raise"
  const std::string path = WriteFile(dir, "programs/p-017.toml", kProgram);
  auto file = LoadProgramFile(path);
  ASSERT_TRUE(file.ok()) << file.error().Message();
  EXPECT_EQ(file->patient_id, "p-017");
  EXPECT_EQ(file->program.name, "Morning");
  EXPECT_EQ(file->program.library, (dir / "exercises").lexically_normal().string());
  ASSERT_EQ(file->program.exercises.size(), 2u);
  EXPECT_EQ(file->program.exercises[0].prescription.repetitions, 8);
  EXPECT_TRUE(file->program.exercises[0].compliance.mirror);
  EXPECT_EQ(file->program.exercises[1].prescription.amplitude, 0.7);
}

// The patient's avatar: the defaults, and a [patient] table's body and skin tone.
TEST(ProgramFile, ReadsThePatientsAvatar) {
  const auto dir = ConfigTestDir();
  WriteConfig(dir, "");
  const std::string plain = WriteFile(dir, "programs/plain.toml",
                                      "library = \"../exercises\"\n[[exercise]]\nexercise = "
                                      "\"raise\"\n");
  auto defaults = LoadProgramFile(plain);
  ASSERT_TRUE(defaults.ok()) << defaults.error().Message();
  EXPECT_EQ(defaults->program.patient_body, "male_average");
  EXPECT_EQ(defaults->program.patient_skin_tone, render::SkinTone::kMediumLight);
  const std::string chosen =
      WriteFile(dir, "programs/chosen.toml",
                "library = \"../exercises\"\n[patient]\nbody = \"female_elderly_short\"\n"
                "skin_tone = \"dark\"\n[[exercise]]\nexercise = \"raise\"\n");
  auto file = LoadProgramFile(chosen);
  ASSERT_TRUE(file.ok()) << file.error().Message();
  EXPECT_EQ(file->program.patient_body, "female_elderly_short");
  EXPECT_EQ(file->program.patient_skin_tone, render::SkinTone::kDark);
}

TEST(ProgramFile, ErrorsNameTheProgramFileAndLine) {
  const auto dir = ConfigTestDir();
  WriteConfig(dir, "");
  const struct {
    std::string text;
    int line;
    std::string reason;
  } cases[] = {
      {"library = \"../exercises\"\n[[exercise]]\nexercise = \"raise\"\namplitude = 2\n", 4,
       "exercise[0].amplitude: 2 is outside (0, 1]"},
      {"library = \"../exercises\"\nname = \"x\"\n", 0,
       "exercise: the program has no exercises (add a [[exercise]] table)"},
      {"library = \"../exercises\"\ntherapist = \"p\"\n[[exercise]]\nexercise = \"raise\"\n", 2,
       "therapist: unknown key"},
      {"library = \"../exercises\"\npatient = \"p\"\n[[exercise]]\nexercise = \"raise\"\n", 2,
       "patient: expected a table, got a string"},
      {"library = \"../exercises\"\n[patient]\nbody = \"../male_average\"\n[[exercise]]\n"
       "exercise = \"raise\"\n",
       3, "patient.body: body name '../male_average' must start with a lowercase letter"},
      {"library = \"../exercises\"\n[patient]\nbody = \"male_average+male_heavy@0.5\"\n"
       "[[exercise]]\nexercise = \"raise\"\n",
       3, "patient.body: \"male_average+male_heavy@0.5\" is a blend; an avatar is one body"},
      {"library = \"../exercises\"\n[patient]\nskin_tone = \"olive\"\n[[exercise]]\n"
       "exercise = \"raise\"\n",
       3,
       "patient.skin_tone: \"olive\" is not one of \"light\", \"medium-light\", \"medium\", "
       "\"medium-dark\", \"dark\""},
      {"library = \"../exercises\"\n[patient]\nhair = \"grey\"\n[[exercise]]\n"
       "exercise = \"raise\"\n",
       3, "patient.hair: unknown key"},
      {"library = \"../exercises\"\n[[exercise]]\nexercise = \"lower\"\n", 3,
       "exercise[0].exercise: no exercise \"lower\" in the library \"" +
           (dir / "exercises").lexically_normal().string() + "\" (no such folder)"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.text);
    const std::string path = WriteFile(dir, "programs/bad.toml", c.text);
    EXPECT_TRUE(FailsWith(LoadProgramFile(path), path, c.line, c.reason));
  }
}

TEST(ProgramFile, TheDaemonReadsItsProgramFromTheFile) {
  const auto dir = ConfigTestDir();
  WriteFile(dir, "programs/p-017.toml", kProgram);
  const std::string path = WriteConfig(dir,
                                       "[session]\npatient_id = \"someone\"\n"
                                       "[program]\nfile = \"programs/p-017.toml\"\n");
  auto config = LoadDaemonConfig(path);
  ASSERT_TRUE(config.ok()) << config.error().Message();
  EXPECT_EQ(config->session.patient_id, "p-017");  // the program file's
  EXPECT_EQ(config->program.name, "Morning");
  EXPECT_EQ(config->program.exercises.size(), 2u);
}

TEST(ProgramFile, TheDaemonReportsTheProgramFilesErrorsAndMixedKeys) {
  const auto dir = ConfigTestDir();
  const std::string program =
      WriteFile(dir, "programs/bad.toml",
                "library = \"../exercises\"\n[[exercise]]\nexercise = \"raise\"\nsets = 0\n");
  const std::string path = WriteConfig(dir, "[program]\nfile = \"programs/bad.toml\"\n");
  EXPECT_TRUE(
      FailsWith(LoadDaemonConfig(path), program, 4, "exercise[0].sets: 0 is outside [1, 20]"));
  WriteFile(dir, "programs/good.toml",
            "library = \"../exercises\"\n[[exercise]]\nexercise = \"raise\"\n");
  const std::string mixed =
      WriteConfig(dir, "[program]\nfile = \"programs/good.toml\"\nname = \"x\"\n");
  EXPECT_TRUE(FailsWith(LoadDaemonConfig(mixed), mixed, 3,
                        "program.name: not with program.file (the program file holds the "
                        "program)"));
  const std::string missing = WriteConfig(dir, "[program]\nfile = \"programs/none.toml\"\n");
  auto result = LoadDaemonConfig(missing);
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.error().line, 2);
  EXPECT_NE(result.error().reason.find("programs/none.toml"), std::string::npos)
      << result.error().Message();
}

TEST(ProgramFile, AnExercisesDefaultPrescriptionFillsWhatTheProgramLeavesOut) {
  const auto dir = ConfigTestDir();
  WriteConfig(dir, "");
  WriteFile(dir, "exercises/raise/exercise.toml",
            "title = \"Raise the arm\"\ndemonstration = \"demo.csv\"\n"
            "[prescription]\namplitude = 0.8\nhold_s = 2\nrepetitions = 12\n"
            "[compliance]\nhold_tolerance_m = 0.1\n");
  const std::string path = WriteFile(dir, "programs/p.toml",
                                     "library = \"../exercises\"\n[[exercise]]\n"
                                     "exercise = \"raise\"\nrepetitions = 6\n");
  auto file = LoadProgramFile(path);
  ASSERT_TRUE(file.ok()) << file.error().Message();
  const ProgramExercise& e = file->program.exercises[0];
  EXPECT_EQ(e.prescription.amplitude, 0.8);  // the entry's
  EXPECT_EQ(e.prescription.hold_s, 2.0);     // the entry's
  EXPECT_EQ(e.prescription.repetitions, 6);  // the program's
  EXPECT_EQ(e.compliance.hold_tolerance_m, 0.1);
}

TEST(ProgramFile, TheShippedProgramsLoad) {
  for (const char* name : {"demo.toml"}) {
    auto file = LoadProgramFile(vt::test::ConfigDir() + "/programs/" + name);
    ASSERT_TRUE(file.ok()) << file.error().Message();
    EXPECT_FALSE(file->patient_id.empty());
    EXPECT_FALSE(file->program.exercises.empty());
  }
}

TEST(ExerciseEntryWriter, WhatIsWrittenReadsBackTheSame) {
  const auto dir = ConfigTestDir();
  WriteFile(dir, "lib/made/motion.bvh", "x");
  WriteFile(dir, "lib/made/analysis.json", "{}");
  ExerciseEntry entry;
  entry.name = "made";
  entry.folder = (dir / "lib/made").string();
  entry.title = "Raise your \"right\" arm\\side";
  entry.demonstration = (dir / "lib/made/motion.bvh").string();
  entry.demonstration_metres_per_unit = 0.0254;
  entry.analysis = (dir / "lib/made/analysis.json").string();
  entry.correction_percent = 25;
  entry.source = "recorded on the unit";
  entry.arm = "right";
  entry.prescription.amplitude = 0.85;
  entry.prescription.hold_s = 1.5;
  entry.prescription.repetitions = 12;
  entry.compliance.constraint_tolerance_m = 0.07;
  entry.constraints.push_back({"ElbowRight", "point", "ShoulderRight", 0.0142925});
  ASSERT_TRUE(WriteExerciseEntry(entry, "a test").ok());
  auto read = LoadExerciseEntry((dir / "lib").string(), "made");
  ASSERT_TRUE(read.ok()) << read.error().Message();
  EXPECT_EQ(read->title, entry.title);
  EXPECT_EQ(read->demonstration, entry.demonstration);
  EXPECT_EQ(read->demonstration_metres_per_unit, 0.0254);
  EXPECT_NE(FormatExerciseEntry(entry, "a test").find("demonstration_unit = \"in\"\n"),
            std::string::npos);
  EXPECT_EQ(read->analysis, entry.analysis);
  EXPECT_EQ(read->correction_percent, 25);
  EXPECT_EQ(read->source, entry.source);
  EXPECT_EQ(read->arm, "right");
  EXPECT_EQ(read->prescription.amplitude, 0.85);
  EXPECT_EQ(read->prescription.hold_s, 1.5);
  EXPECT_EQ(read->prescription.repetitions, 12);
  EXPECT_EQ(read->compliance.constraint_tolerance_m, 0.07);
  ASSERT_EQ(read->constraints.size(), 1u);
  EXPECT_EQ(read->constraints[0].joint, "ElbowRight");
  EXPECT_EQ(read->constraints[0].type, "point");
  EXPECT_EQ(read->constraints[0].reference, "ShoulderRight");
  EXPECT_NEAR(read->constraints[0].deviation_m, 0.0142925, 1e-9);
}

// A unit with no name in exercise.toml (CMU ASF units) or none at all is left out: the key is
// never written with a value the reader refuses.
TEST(ExerciseEntryWriter, WritesOnlyAUnitTheReaderNames) {
  ExerciseEntry entry;
  entry.name = "made";
  entry.title = "T";
  entry.demonstration = "/x/motion.bvh";
  for (const double metres : {0.0, 0.0254 / 0.45}) {
    entry.demonstration_metres_per_unit = metres;
    EXPECT_EQ(FormatExerciseEntry(entry, "a test").find("demonstration_unit"), std::string::npos)
        << metres;
  }
  entry.demonstration_metres_per_unit = 0.01;
  EXPECT_NE(FormatExerciseEntry(entry, "a test").find("demonstration_unit = \"cm\"\n"),
            std::string::npos);
}

}  // namespace
}  // namespace vt::config
