// The compliance subcommands of the real binary: score and simulate, with the shipped patient
// profiles (config/patients).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli_runner.h"
#include "test_support.h"

namespace vt {
namespace {

using nlohmann::json;
using test::RunCli;

const std::string kExercise =
    vt::test::ConfigDir() + "/exercises/shoulder-abduction-right/demonstration.csv";

TEST(CliScore, PrintsTheContractFields) {
  const auto run = RunCli("score --exercise " + test::SharedData("uiprmd_m07_s01_e01_correct.csv") +
                          " --performance " +
                          test::SharedData("uiprmd_m07_s01_e02_correct.csv") + " --json");
  ASSERT_EQ(run.status, 0) << run.err;
  const json out = json::parse(run.out);
  for (const char* key : {"trajectory_m", "apex_m", "hold_m", "violations", "score"}) {
    EXPECT_TRUE(out.contains(key)) << key;
  }
  EXPECT_TRUE(out["violations"].is_array());
  EXPECT_GE(out["score"].get<double>(), 0);
  EXPECT_LE(out["score"].get<double>(), 100);
  EXPECT_EQ(out["alignment"], "phases");
}

TEST(CliScore, BadInputsFailWithTheirName) {
  const auto missing = RunCli("score --exercise " + kExercise + " --performance /nonexistent.csv");
  EXPECT_EQ(missing.status, 66);
  EXPECT_NE(missing.err.find("/nonexistent.csv"), std::string::npos) << missing.err;
  const auto usage = RunCli("score --exercise " + kExercise);
  EXPECT_NE(usage.status, 0);
}

json Simulate(const std::string& profile, const std::string& extra = "") {
  const auto run = RunCli("simulate --exercise " + kExercise + " --patient " + profile +
                          " --reps 6 --amplitude 0.9 --hold 2 --wait 3 --speed 1 --json " + extra);
  EXPECT_EQ(run.status, 0) << run.err;
  return run.status == 0 ? json::parse(run.out) : json::object();
}

TEST(CliSimulate, EveryShippedProfileDrivesItsPolicy) {
  const json healthy = Simulate("healthy");
  ASSERT_EQ(healthy["repetitions"].size(), 6u);
  for (const json& r : healthy["repetitions"]) {
    EXPECT_EQ(r["parameters"]["amplitude"], 0.9);
    EXPECT_EQ(r["parameters"]["hold_s"], 2.0);
    EXPECT_EQ(r["parameters"]["speed"], 1.0);
    for (const char* key : {"trajectory_m", "apex_m", "hold_m", "score"}) {
      EXPECT_TRUE(r["metrics"].contains(key)) << key;
    }
  }
  EXPECT_LT(healthy["repetitions"].back()["parameters"]["wait_s"].get<double>(), 3.0);

  const json limited = Simulate("limited-rom");
  for (size_t i = 1; i < limited["repetitions"].size(); ++i) {
    const double a = limited["repetitions"][i]["parameters"]["amplitude"];
    EXPECT_LT(a, 0.9);
    EXPECT_GE(a, 0.75 * 0.9 - 1e-9);
  }

  const json fatigue = Simulate("fatigue");
  EXPECT_LT(fatigue["repetitions"].back()["parameters"]["hold_s"].get<double>(), 2.0);

  const json slow = Simulate("slow");
  EXPECT_LT(slow["repetitions"].back()["parameters"]["speed"].get<double>(), 1.0);

  const json bent = Simulate("bent-elbow");
  bool elbow = false;
  for (const json& v : bent["repetitions"][0]["metrics"]["violations"]) {
    elbow = elbow || (v["violated"] == true && v["joint"] == "ElbowRight");
  }
  EXPECT_TRUE(elbow);

  const json tremor = Simulate("tremor");
  EXPECT_GE(tremor["repetitions"][0]["metrics"]["score"].get<double>(), 80);
}

TEST(CliSimulate, ABadProfileFailsWithItsName) {
  const std::string dir = test::TempDir("cli-simulate").string();
  const std::string bad = dir + "/bad.toml";
  FILE* f = std::fopen(bad.c_str(), "w");
  ASSERT_NE(f, nullptr);
  std::fputs("reachable_fraction = 2.0\n", f);
  std::fclose(f);
  const auto run = RunCli("simulate --exercise " + kExercise + " --patient " + bad);
  EXPECT_EQ(run.status, 65);
  EXPECT_NE(run.err.find(bad + ":1"), std::string::npos) << run.err;
  const auto missing = RunCli("simulate --exercise " + kExercise + " --patient nosuchprofile");
  EXPECT_EQ(missing.status, 66);
  EXPECT_NE(missing.err.find("nosuchprofile"), std::string::npos) << missing.err;
}

}  // namespace
}  // namespace vt
