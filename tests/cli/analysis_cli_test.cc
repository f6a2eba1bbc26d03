// The analysis subcommands of the real binary: analyze, parameterize, correct.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "cli_runner.h"
#include "motion/bvh.h"
#include "motion/skeleton_stream_csv.h"
#include "test_support.h"

namespace vt {
namespace {

using nlohmann::json;
using test::RunCli;

const std::string kExercise =
    vt::test::ConfigDir() + "/exercises/shoulder-abduction-right/demonstration.csv";

TEST(CliAnalyze, PrintsTheContractFields) {
  const auto run = RunCli("analyze " + kExercise + " --json");
  ASSERT_EQ(run.status, 0) << run.err;
  const json out = json::parse(run.out);
  for (const char* key : {"frames", "fps", "duration_s", "arm", "parameterizable", "apex", "phases",
                          "amplitude_m", "constraints"}) {
    EXPECT_TRUE(out.contains(key)) << key;
  }
  EXPECT_EQ(out["frames"], 63);
  EXPECT_EQ(out["arm"], "right");
  EXPECT_TRUE(out["parameterizable"].get<bool>());
  const int a1 = out["apex"][0], a2 = out["apex"][1];
  EXPECT_LE(a1, a2);
  EXPECT_EQ(out["phases"]["init"], json({0, a1}));
  EXPECT_EQ(out["phases"]["return"], json({a2, 62}));
  ASSERT_FALSE(out["constraints"].empty());
  for (const auto& c : out["constraints"]) {
    EXPECT_TRUE(c["type"] == "point" || c["type"] == "plane");
    EXPECT_TRUE(c.contains("joint") && c.contains("reference") && c.contains("deviation_m"));
  }
}

TEST(CliAnalyze, ReportsAMotionThatCannotBeParameterized) {
  const auto run =
      RunCli("analyze " + test::SharedData("irds_215_shoulder-flexion-right_07_incorrect.csv") +
             " --json");
  ASSERT_EQ(run.status, 0) << run.err;
  const json out = json::parse(run.out);
  EXPECT_FALSE(out["parameterizable"].get<bool>());
  EXPECT_TRUE(out["apex"].is_null());
  EXPECT_TRUE(out["phases"].is_null());
  EXPECT_FALSE(out["reason"].get<std::string>().empty());
}

TEST(CliAnalyze, BadFilesFailWithTheirName) {
  const auto dir = test::TempDir("cli_analyze_bad");
  const std::string bad = (dir / "bad.bvh").string();
  std::ofstream(bad) << "HIERARCHY\nROOT Hips\n{\n\tOFFSET 0 0\n";
  auto run = RunCli("analyze " + bad + " --json");
  EXPECT_EQ(run.status, 65);
  EXPECT_NE(run.err.find(bad + ":4:"), std::string::npos) << run.err;
  EXPECT_TRUE(run.out.empty());
  run = RunCli("analyze " + (dir / "missing.csv").string() + " --json");
  EXPECT_EQ(run.status, 66);
}

TEST(CliParameterize, WritesThePrescribedMotion) {
  const auto dir = test::TempDir("cli_parameterize");
  const std::string out = (dir / "p.bvh").string();
  const auto run = RunCli("parameterize " + kExercise +
                          " --amplitude 0.8 --hold 2 --wait 1 --speed 1 --reps 2 -o " + out);
  ASSERT_EQ(run.status, 0) << run.err;
  const json summary = json::parse(run.out);
  auto doc = motion::ReadBvhFile(out);
  ASSERT_TRUE(doc.ok()) << doc.error().Message();
  EXPECT_EQ(doc->clip.frame_count(), summary["frames"].get<int>());
  const double duration = summary["duration_s"];
  EXPECT_NEAR(duration,
              2 * (summary["init_s"].get<double>() + 2 + summary["return_s"].get<double>()) + 1,
              1e-9);
  EXPECT_NEAR(doc->clip.duration(), duration, 1.0 / 30);
}

TEST(CliParameterize, RefusesOutOfRangePrescriptions) {
  const auto dir = test::TempDir("cli_parameterize_bad");
  auto run = RunCli("parameterize " + kExercise +
                    " --amplitude 1.5 --hold 2 --wait 1 --speed 1 -o " + (dir / "p.bvh").string());
  EXPECT_EQ(run.status, 64);
  EXPECT_NE(run.err.find("amplitude must be in (0, 1]"), std::string::npos) << run.err;
  run = RunCli("parameterize " + kExercise + " --amplitude 0.5 --hold 2 --wait 1 -o x.bvh");
  EXPECT_EQ(run.status, 64);  // --speed missing
}

TEST(CliCorrect, EnforcesTheConstraintsAndReportsThem) {
  const auto dir = test::TempDir("cli_correct");
  const std::string out = (dir / "c.csv").string();
  const auto run = RunCli("correct " + kExercise + " --percent 100 -o " + out);
  ASSERT_EQ(run.status, 0) << run.err;
  const json report = json::parse(run.out);
  ASSERT_FALSE(report["constraints"].empty());
  for (const auto& c : report["constraints"]) {
    EXPECT_LE(c["deviation_after_m"].get<double>(), 0.001);
    EXPECT_GT(c["deviation_before_m"].get<double>(), c["deviation_after_m"].get<double>());
  }
  auto stream = motion::ReadSkeletonStreamCsvFile(out);
  ASSERT_TRUE(stream.ok()) << stream.error().Message();
  EXPECT_EQ(RunCli("correct " + kExercise + " --percent 120 -o " + out).status, 64);
}

}  // namespace
}  // namespace vt
