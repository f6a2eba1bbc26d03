// `vtherapist render` through the real binary: one 1280x720 PNG frame, a numbered sequence of a
// whole repetition, and the usage and input errors.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_runner.h"
#include "render/png_io.h"
#include "test_support.h"

namespace vt {
namespace {

using nlohmann::json;
using test::RunCli;

const std::string kExercise =
    vt::test::ConfigDir() + "/exercises/shoulder-abduction-right/demonstration.csv";

TEST(CliRender, WritesOneKioskFrameAtTheGivenTime) {
  const auto dir = test::TempDir("cli_render_one_frame");
  const std::string out = (dir / "frame.png").string();
  const auto run = RunCli("render " + kExercise +
                          " --amplitude 0.8 --hold 0.5 --wait 0 --speed 1 --time 1.0 --png " + out +
                          " --samples 0");
  ASSERT_EQ(run.status, 0) << run.err;
  const json summary = json::parse(run.out);
  EXPECT_EQ(summary["frames"], 1);
  EXPECT_EQ(summary["output"], out);
  auto image = render::ReadPng(out);
  ASSERT_TRUE(image.ok()) << image.error().Message();
  EXPECT_EQ(image->width, 1280);
  EXPECT_EQ(image->height, 720);
  // The therapist is there: many blue pixels.
  int blue = 0;
  for (int y = 0; y < image->height; y += 2) {
    for (int x = 0; x < image->width; x += 2) {
      const uint8_t* p = image->Pixel(x, y);
      if (p[2] > p[0] + 40 && p[2] > p[1] + 15) ++blue;
    }
  }
  EXPECT_GT(blue, 2000);
}

TEST(CliRender, WritesTheWholeRepetitionAsANumberedSequence) {
  const auto dir = test::TempDir("cli_render_sequence");
  const auto run = RunCli("render " + kExercise + " --speed 2 --fps 10 --frames " + dir.string() +
                          " --samples 0 --backend osmesa");
  ASSERT_EQ(run.status, 0) << run.err;
  const json summary = json::parse(run.out);
  const int frames = summary["frames"];
  EXPECT_GT(frames, 5);
  EXPECT_EQ(summary["backend"], "osmesa");
  EXPECT_TRUE(std::filesystem::exists(dir / "frame_00000.png"));
  char last[32];
  std::snprintf(last, sizeof(last), "frame_%05d.png", frames - 1);
  EXPECT_TRUE(std::filesystem::exists(dir / last));
  std::snprintf(last, sizeof(last), "frame_%05d.png", frames);
  EXPECT_FALSE(std::filesystem::exists(dir / last));
}

// The therapist as a human body (the default) or as capsules, and another body.
TEST(CliRender, DrawsTheTherapistAsTheChosenFigure) {
  const auto dir = test::TempDir("cli_render_figures");
  auto skin = [](const render::Image& image) {
    int n = 0;
    for (int y = 0; y < image.height; y += 2) {
      for (int x = 0; x < image.width; x += 2) {
        const uint8_t* p = image.Pixel(x, y);
        n += p[0] > p[2] + 40 && p[1] > p[2] + 10 && p[0] > p[1] ? 1 : 0;  // warm skin
      }
    }
    return n;
  };
  for (const auto& [flags, human] : {std::pair{std::string(""), true},
                                     {" --figure human --body male_heavy", true},
                                     {" --figure capsules", false}}) {
    SCOPED_TRACE(flags);
    const std::string out = (dir / "frame.png").string();
    const auto run =
        RunCli("render " + kExercise + " --time 1.0 --png " + out + " --samples 0" + flags);
    ASSERT_EQ(run.status, 0) << run.err;
    EXPECT_EQ(json::parse(run.out)["figure"], human ? "human" : "capsules");
    auto image = render::ReadPng(out);
    ASSERT_TRUE(image.ok()) << image.error().Message();
    if (human) {
      EXPECT_GT(skin(*image), 300) << "a face, forearms and hands";
    } else {
      EXPECT_EQ(skin(*image), 0) << "a capsule figure is all blue";
    }
  }
  // A body that is not shipped is a device that cannot be used, named; a bad name is usage.
  auto run = RunCli("render " + kExercise + " --time 1 --png " + (dir / "x.png").string() +
                    " --body nobody");
  EXPECT_EQ(run.status, 69);
  EXPECT_NE(run.err.find("nobody_lowpoly.glb"), std::string::npos) << run.err;
  run = RunCli("render " + kExercise + " --time 1 --png " + (dir / "x.png").string() +
               " --body ../bodies/male_average");
  EXPECT_EQ(run.status, 64);
  run = RunCli("render " + kExercise + " --time 1 --png " + (dir / "x.png").string() +
               " --figure stick");
  EXPECT_EQ(run.status, 64);
}

TEST(CliRender, RejectsBadUsageAndMissingFiles) {
  const auto dir = test::TempDir("cli_render_errors");
  const std::string out = (dir / "x.png").string();
  auto run = RunCli("render " + kExercise + " --png " + out);  // no --time
  EXPECT_EQ(run.status, 64);
  EXPECT_NE(run.err.find("--time"), std::string::npos) << run.err;
  run = RunCli("render " + kExercise + " --time 1 --png " + out + " --backend vulkan");
  EXPECT_EQ(run.status, 64);
  EXPECT_NE(run.err.find("vulkan"), std::string::npos) << run.err;
  run = RunCli("render " + kExercise + " --time 1 --png " + out + " --amplitude 2");
  EXPECT_EQ(run.status, 64);
  run = RunCli("render /nonexistent/exercise.csv --time 1 --png " + out);
  EXPECT_EQ(run.status, 66);
  EXPECT_NE(run.err.find("/nonexistent/exercise.csv"), std::string::npos) << run.err;
  run = RunCli("render " + kExercise + " --time 1 --png /nonexistent/dir/x.png --samples 0");
  EXPECT_EQ(run.status, 73);
  EXPECT_NE(run.err.find("/nonexistent/dir/x.png"), std::string::npos) << run.err;
  run = RunCli("render " + kExercise + " --frames /nonexistent/dir");
  EXPECT_EQ(run.status, 73);
}

}  // namespace
}  // namespace vt
