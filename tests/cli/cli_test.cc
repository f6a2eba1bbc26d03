#include <gtest/gtest.h>

#include <fstream>

#include "cli_runner.h"
#include "motion/bvh.h"
#include "motion/skeleton_stream_csv.h"
#include "test_support.h"

namespace vt {
namespace {

using test::RunCli;

TEST(Cli, HelpListsTheSubcommands) {
  const auto run = RunCli("--help");
  EXPECT_EQ(run.status, 0);
  EXPECT_NE(run.out.find("convert"), std::string::npos);
}

TEST(Cli, UnknownSubcommandIsAUsageError) {
  const auto run = RunCli("frobnicate");
  EXPECT_EQ(run.status, 64);
}

TEST(CliConvert, CsvToBvhToCsvRoundTrip) {
  const auto dir = test::TempDir("cli_convert");
  const std::string bvh = (dir / "out.bvh").string(), csv = (dir / "out.csv").string();
  auto run = RunCli("convert " + test::SharedData("kimore_es1_p1.csv") + " " + bvh);
  ASSERT_EQ(run.status, 0) << run.err;
  auto doc = motion::ReadBvhFile(bvh);
  ASSERT_TRUE(doc.ok()) << doc.error().Message();
  EXPECT_EQ(doc->clip.frame_count(), 505);
  run = RunCli("convert " + bvh + " " + csv);
  ASSERT_EQ(run.status, 0) << run.err;
  auto stream = motion::ReadSkeletonStreamCsvFile(csv);
  ASSERT_TRUE(stream.ok()) << stream.error().Message();
  EXPECT_EQ(stream->frame_count(), 505);
  EXPECT_GE(stream->JointIndex("WristLeft"), 0);
}

TEST(CliConvert, BvhToBvhRewritesTheFile) {
  const auto dir = test::TempDir("cli_convert_bvh");
  const std::string out = (dir / "cmu.bvh").string();
  const auto run = RunCli("convert " + test::SharedData("cmu_13_29.bvh") + " " + out);
  ASSERT_EQ(run.status, 0) << run.err;
  auto doc = motion::ReadBvhFile(out);
  ASSERT_TRUE(doc.ok()) << doc.error().Message();
  EXPECT_EQ(doc->clip.frame_count(), 4593);
  EXPECT_EQ(doc->skeleton.name(0), "Hips");
}

TEST(CliConvert, MalformedInputNamesFileAndLine) {
  const auto dir = test::TempDir("cli_convert_bad");
  const std::string bad = (dir / "bad.csv").string();
  std::ofstream(bad) << "# format: skeleton-stream-csv 1\nt,Head.x,Head.y,Head.z\n0.0,1,2\n";
  const auto run = RunCli("convert " + bad + " " + (dir / "out.bvh").string());
  EXPECT_EQ(run.status, 65);
  EXPECT_NE(run.err.find(bad + ":3: "), std::string::npos) << run.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "out.bvh"));
}

TEST(CliConvert, UnknownExtensionsAreRefused) {
  const auto dir = test::TempDir("cli_convert_ext");
  auto run =
      RunCli("convert " + test::SharedData("kimore_es1_p1.csv") + " " + (dir / "out.fbx").string());
  EXPECT_EQ(run.status, 64);
  EXPECT_NE(run.err.find("unknown motion format"), std::string::npos) << run.err;
  run = RunCli("convert /nonexistent/in.bvh " + (dir / "out.csv").string());
  EXPECT_EQ(run.status, 66);
  EXPECT_NE(run.err.find("/nonexistent/in.bvh"), std::string::npos) << run.err;
}

}  // namespace
}  // namespace vt
