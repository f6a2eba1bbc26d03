#include "config/patient_profile_file.h"

#include <gtest/gtest.h>

#include <string>

#include "config_files.h"
#include "test_paths.h"

namespace vt::config {
namespace {

using motion::PatientProfile;
using motion::SimulatedArm;
using motion::SimulatedConstraintError;
using test::ConfigTestDir;
using test::FailsWith;
using test::WriteFile;

std::string ShippedProfile(const std::string& name) {
  return vt::test::ConfigDir() + "/patients/" + name + ".toml";
}

// Every field equal, names and all.
void ExpectSameProfile(const PatientProfile& a, const PatientProfile& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.reachable_fraction, b.reachable_fraction);
  EXPECT_EQ(a.hold_endurance_s, b.hold_endurance_s);
  EXPECT_EQ(a.fatigue_s_per_rep, b.fatigue_s_per_rep);
  EXPECT_EQ(a.sag_fraction, b.sag_fraction);
  EXPECT_EQ(a.lag_s, b.lag_s);
  EXPECT_EQ(a.speed_fraction, b.speed_fraction);
  EXPECT_EQ(a.tremor_m, b.tremor_m);
  EXPECT_EQ(a.tremor_hz, b.tremor_hz);
  EXPECT_EQ(a.jitter_m, b.jitter_m);
  EXPECT_EQ(a.constraint_error, b.constraint_error);
  EXPECT_EQ(a.elbow_bend_deg, b.elbow_bend_deg);
  EXPECT_EQ(a.arm, b.arm);
  EXPECT_EQ(a.mirrors, b.mirrors);
  EXPECT_EQ(a.seed, b.seed);
}

// Each shipped profile is the struct's defaults except for what it simulates.
TEST(PatientProfileFile, ShippedProfilesDifferFromDefaultsOnlyInWhatTheySimulate) {
  struct Case {
    const char* name;
    void (*expected)(PatientProfile*);
  };
  const Case cases[] = {
      {"healthy", [](PatientProfile*) {}},
      {"limited-rom", [](PatientProfile* p) { p->reachable_fraction = 0.7; }},
      {"fatigue",
       [](PatientProfile* p) {
         p->hold_endurance_s = 2.5;
         p->fatigue_s_per_rep = 0.6;
       }},
      {"slow",
       [](PatientProfile* p) {
         p->speed_fraction = 0.6;
         p->lag_s = 0.4;
       }},
      {"tremor",
       [](PatientProfile* p) {
         p->tremor_m = 0.02;
         p->tremor_hz = 5;
       }},
      {"bent-elbow",
       [](PatientProfile* p) {
         p->constraint_error = SimulatedConstraintError::kBentElbow;
         p->elbow_bend_deg = 40;
       }},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const auto profile = LoadPatientProfile(ShippedProfile(c.name));
    ASSERT_TRUE(profile.ok()) << profile.error().Message();
    PatientProfile expected;
    expected.name = c.name;
    c.expected(&expected);
    ExpectSameProfile(*profile, expected);
  }
}

TEST(PatientProfileFile, SilentFileGivesStructDefaultsNamedAfterTheFile) {
  const auto dir = ConfigTestDir();
  const auto profile = LoadPatientProfile(WriteFile(dir, "quiet.toml", "# nothing\n"));
  ASSERT_TRUE(profile.ok()) << profile.error().Message();
  PatientProfile expected;
  expected.name = "quiet";
  ExpectSameProfile(*profile, expected);
}

TEST(PatientProfileFile, ReadsEveryField) {
  const auto dir = ConfigTestDir();
  const auto path = WriteFile(dir, "all.toml",
                              "name = \"everything\"\n"
                              "reachable_fraction = 0.5\n"
                              "hold_endurance_s = 4\n"
                              "fatigue_s_per_rep = 0.25\n"
                              "sag_fraction = 0.3\n"
                              "lag_s = 0.2\n"
                              "speed_fraction = 0.8\n"
                              "tremor_m = 0.01\n"
                              "tremor_hz = 7.5\n"
                              "jitter_m = 0\n"
                              "constraint_error = \"bent-elbow\"\n"
                              "elbow_bend_deg = 20\n"
                              "arm = \"left\"\n"
                              "mirrors = true\n"
                              "seed = 9223372036854775807\n");
  const auto profile = LoadPatientProfile(path);
  ASSERT_TRUE(profile.ok()) << profile.error().Message();
  PatientProfile expected;
  expected.name = "everything";
  expected.reachable_fraction = 0.5;
  expected.hold_endurance_s = 4;
  expected.fatigue_s_per_rep = 0.25;
  expected.sag_fraction = 0.3;
  expected.lag_s = 0.2;
  expected.speed_fraction = 0.8;
  expected.tremor_m = 0.01;
  expected.tremor_hz = 7.5;
  expected.jitter_m = 0;
  expected.constraint_error = SimulatedConstraintError::kBentElbow;
  expected.elbow_bend_deg = 20;
  expected.arm = SimulatedArm::kLeft;
  expected.mirrors = true;
  expected.seed = 9223372036854775807ULL;
  ExpectSameProfile(*profile, expected);
}

TEST(PatientProfileFile, RejectsValuesOutsideTheirRanges) {
  const auto dir = ConfigTestDir();
  struct Case {
    const char* line;
    const char* reason;
  };
  const Case cases[] = {
      {"reachable_fraction = 0", "reachable_fraction: 0 is outside (0, 1]"},
      {"reachable_fraction = 1.2", "reachable_fraction: 1.2 is outside (0, 1]"},
      {"speed_fraction = 0.0", "speed_fraction: 0 is outside (0, 1]"},
      {"lag_s = -0.1", "lag_s: -0.1 is outside [0, 10]"},
      {"hold_endurance_s = -1", "hold_endurance_s: -1 is outside [0, 1e+09]"},
      {"tremor_m = nan", "tremor_m: nan is not a finite number"},
      {"seed = -1", "seed: -1 is outside [0, 9223372036854775807]"},
      {"constraint_error = \"bent\"",
       "constraint_error: \"bent\" is not one of \"none\", \"bent-elbow\""},
      {"arm = \"up\"", "arm: \"up\" is not one of \"same\", \"left\", \"right\""},
      {"mirrors = \"yes\"", "mirrors: expected a boolean, got a string"},
      {"seed = 1.5", "seed: expected an integer, got a float"},
      {"name = \"\"", "name: must not be empty"},
      {"tremor_mm = 0.01", "tremor_mm: unknown key"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.line);
    const auto path = WriteFile(dir, "bad.toml", std::string("# a comment\n") + c.line + "\n");
    EXPECT_TRUE(FailsWith(LoadPatientProfile(path), path, 2, c.reason));
  }
}

TEST(PatientProfileFile, ReportsEveryErrorInFileOrder) {
  const auto dir = ConfigTestDir();
  const auto path = WriteFile(dir, "bad.toml", "zzz = 1\nlag_s = 99\naaa = 2\n");
  std::vector<Error> errors;
  const auto profile = LoadPatientProfile(path, &errors);
  EXPECT_TRUE(FailsWith(profile, path, 1, "zzz: unknown key"));
  ASSERT_EQ(errors.size(), 3u);
  EXPECT_EQ(errors[1].Message(), path + ":2: lag_s: 99 is outside [0, 10]");
  EXPECT_EQ(errors[2].Message(), path + ":3: aaa: unknown key");
}

TEST(PatientProfileFile, MissingFileIsAnErrorWithoutLine) {
  const auto path = (ConfigTestDir() / "absent.toml").string();
  EXPECT_TRUE(FailsWith(LoadPatientProfile(path), path, 0, "no such file"));
}

TEST(PatientProfileFile, SyntaxErrorGivesTheParsersLine) {
  const auto dir = ConfigTestDir();
  const auto path = WriteFile(dir, "broken.toml", "lag_s = 0.2\ntremor_m = = 1\n");
  const auto profile = LoadPatientProfile(path);
  ASSERT_FALSE(profile.ok());
  EXPECT_EQ(profile.error().file, path);
  EXPECT_EQ(profile.error().line, 2);
  EXPECT_FALSE(profile.error().reason.empty());
}

}  // namespace
}  // namespace vt::config
